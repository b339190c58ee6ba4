#!/usr/bin/env python3
"""The robustness study of `tvsmc study` with its runs on a Dask cluster, timed against the CLI.

    pip install ./python "dask[distributed]"
    cargo build --release
    python3 examples/python/dask_study.py [--config configs/s3-pp-dsmc-dist.toml] \
        [--runs 200] [--seed 1] [--workers 2] [--scheduler tcp://host:8786]

Runs `tvsmc.study(cfg, runs, seed, executor=client.get_executor())` on a
`LocalCluster(n_workers=--workers, threads_per_worker=1)` (or the cluster at `--scheduler`),
then `tvsmc study` on the same config (`[scenario] path = "numeric"`, the package's gains, in a
temporary copy) and checks that runs.csv, summary.csv and winners.csv are the same bytes. Prints
both wall times (the figure of docs/python.md) and the summary's medians.
"""
import argparse
import pathlib
import subprocess
import tempfile
import time

from distributed import Client, LocalCluster

import tvsmc

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--config", default=str(ROOT / "configs" / "s3-pp-dsmc-dist.toml"))
    p.add_argument("--runs", type=int, default=200)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--scheduler", default=None, help="an existing cluster's address")
    p.add_argument("--tvsmc", default=str(ROOT / "target" / "release" / "tvsmc"))
    a = p.parse_args()

    cfg = tvsmc.Config.from_file(a.config)
    cfg["scenario.path"] = "numeric"
    if a.scheduler:
        client, cluster = Client(a.scheduler), None
    else:
        cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, dashboard_address=None)
        client = Client(cluster)
    try:
        client.run(lambda: __import__("tvsmc"))  # import in every worker before timing
        start = time.perf_counter()
        r = tvsmc.study(cfg, a.runs, a.seed, executor=client.get_executor())
        dask_s = time.perf_counter() - start
    finally:
        client.close()
        if cluster is not None:
            cluster.close()

    with tempfile.TemporaryDirectory() as d:
        path = pathlib.Path(cfg.base_dir) / f".dask-study-{pathlib.Path(a.config).stem}.toml"
        path.write_text(cfg.to_toml())
        try:
            start = time.perf_counter()
            subprocess.run([a.tvsmc, "study", "--config", str(path), "--runs", str(a.runs),
                            "--seed", str(a.seed), "--out", d], check=True, capture_output=True)
            cli_s = time.perf_counter() - start
        finally:
            path.unlink()
        same = all((pathlib.Path(d) / f"{k}.csv").read_text() == r[f"{k}_csv"]
                   for k in ["runs", "summary", "winners"])

    s = r["summary"]
    print(f"{a.runs} runs x {len(set(r['runs']['law']))} laws; Dask ({a.scheduler or f'{a.workers} local workers'}) "
          f"{dask_s:.1f} s, tvsmc study {cli_s:.1f} s: ratio {dask_s / cli_s:.2f}; "
          f"CSVs {'identical' if same else 'DIFFER'}")
    for law, metric, median in zip(s["law"], s["metric"], s["median"]):
        if metric == "rms_error":
            print(f"  {law:24s} median RMS error {median:.4g} mm")


if __name__ == "__main__":
    main()
