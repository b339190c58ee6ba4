#!/usr/bin/env python3
"""Quickstart of the `tvsmc` Python package: a config, its gains along the reference, one
simulated run and a plot of the tip error.

    pip install ./python            # once, from the repository's root (docs/python.md)
    python3 examples/python/quickstart.py [--config configs/s2-pp-dsmc.toml] [--duration 20]

Writes out/quickstart_tip_error.png when matplotlib is installed (`pip install matplotlib`);
without it, prints the figures and says so.
"""
import argparse
import pathlib
import time

import numpy as np

import tvsmc

ROOT = pathlib.Path(__file__).resolve().parents[2]


def tip_error_mm(r):
    """‖point − point*‖ per row, mm: the arm's end point (X, Y) or a robot's tip (x, y, z)."""
    axes = ["X", "Y"] if "X" in r else ["tip_x", "tip_y", "tip_z"]
    d = np.stack([r[a] - r[a + "_ref"] for a in axes])
    return 1e3 * np.sqrt((d ** 2).sum(axis=0))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--config", default=str(ROOT / "configs" / "s2-pp-dsmc.toml"))
    p.add_argument("--duration", type=float, default=None, help="s (default: the config's)")
    p.add_argument("--out", default=str(ROOT / "out" / "quickstart_tip_error.png"))
    a = p.parse_args()

    cfg = tvsmc.Config.from_file(a.config)
    print(cfg, "law", cfg.get("sliding.law", "(default)"))
    if a.duration is not None:
        cfg["simulation.duration"] = a.duration

    # The gains along the reference: arrays shaped (len(times), ...).
    g = tvsmc.gains(cfg, np.linspace(0.0, 1.0, 11))
    n = cfg.n_joints
    print(f"gains at 11 times: T {g['T'].shape}, D {g['D'].shape}, Lambda {g['Lambda'].shape}")
    print("Lambda(0) =", np.diag(g["Lambda"][0]), " D(0)[0, :n] =", g["D"][0, 0, :n])

    # One run, as `tvsmc simulate --path numeric`: the columns of trajectory.csv and the summary.
    start = time.perf_counter()
    r = tvsmc.simulate(cfg)
    elapsed = time.perf_counter() - start
    s = r["summary"]
    e = tip_error_mm(r)
    rms = s.get("rms_err_mm", s.get("rms_tip_err_mm"))
    print(f"simulated {r['t'][-1]:g} s ({len(r['t'])} ticks) in {elapsed:.2f} s; "
          f"tip error over t >= 2 s: RMS {rms:.4g} mm; max over the run {e.max():.4g} mm")

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (pip install matplotlib): no plot")
        return
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.semilogy(r["t"], np.maximum(e, 1e-9))
    ax.set_xlabel("t (s)")
    ax.set_ylabel("tip error (mm)")
    ax.set_title(f"{s['scenario']}: tip error")
    ax.grid(True, which="both", alpha=0.3)
    out = pathlib.Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print("wrote", out)


if __name__ == "__main__":
    main()
