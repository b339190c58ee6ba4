"""The per-tick overhead of ``tvsmc.Controller.compute`` over the Rust step it wraps (issue 23:
"≤ 2 µs on Panda's generated path, both measured in one run"). A benchmark, not a test.

In one process, on one controller and the same inputs (``--ticks`` lines 1 ms apart: Panda's
reference off by a slow wave per joint, as python/tests/test_controller.py's), after a warm-up
pass of each:

- **Rust**: ``Controller._time_steps(t, q, qd)`` runs the steps ``compute`` runs
  (``Session::step`` and its answer: τ into a buffer, σ kept) in a Rust loop with the GIL
  released, no Python between ticks, each step between two ``Instant::now()``;
- **Python**: a Python loop of ``ctl.compute(t[k], q[k], qd[k], out=buf)`` (the rows prepared
  beforehand; ``qd`` None with an observer, as in the Rust loop), each call between two
  ``time.perf_counter_ns()``.

Each starts from ``reset()``, so both loops compute the same ticks. It reports the p50 (and p10,
p90) per tick of each, the difference of the p50s (the overhead), and the same as means of
untimed loops (the whole loop's wall time over the ticks: no clock read per tick). The clocks'
own costs (an empty timed region) are printed apart, not subtracted. ``--rounds`` repeats the
pair, interleaved, and reports each round and the median of the rounds' differences.

    python python/bench/overhead.py                      # Panda, generated path
    python python/bench/overhead.py --path numeric       # the numeric path, for comparison
    python python/bench/overhead.py --config configs/s2-pp-dsmc.toml

Run it on a release install (``pip install ./python``): the dev build CI tests is ~10× slower.
"""

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import tvsmc

REPO = Path(__file__).resolve().parents[2]


def inputs(cfg, ticks, path):
    """(t, q, qd): `ticks` rows 1 ms apart, the reference off by up to 0.05 rad per joint."""
    t = np.arange(ticks) * 1e-3
    xs = tvsmc.gains(cfg, t, path=path)["xs"]
    n = cfg.n_joints
    phase = np.arange(n)
    q = xs[:, :n] + 0.05 * np.sin(7 * t[:, None] + phase)
    qd = xs[:, n:] + 0.35 * np.cos(7 * t[:, None] + phase + 1)
    return t, np.ascontiguousarray(q), np.ascontiguousarray(qd)


def python_loop(ctl, t, q, qd, timed=True):
    """Per-call ns of compute(t_k, q_k, qd_k, out=buf) (timed), or the loop's total ns."""
    ctl.reset()
    buf = np.empty(ctl.n_joints)
    # With an observer qd is not passed (not read), as in the Rust loop.
    rows = [(float(t[k]), q[k], None if ctl.observes else qd[k]) for k in range(len(t))]
    compute = ctl.compute
    clock = time.perf_counter_ns
    if not timed:
        start = clock()
        for tk, qk, qdk in rows:
            compute(tk, qk, qdk, out=buf)
        total = clock() - start
        ctl.reset()
        return np.array([float(total)])
    ns = np.empty(len(rows))
    for k, (tk, qk, qdk) in enumerate(rows):
        start = clock()
        compute(tk, qk, qdk, out=buf)
        ns[k] = clock() - start
    ctl.reset()
    return ns


def python_clock_ns(count=20000):
    """p50 of an empty region between two perf_counter_ns() calls."""
    clock = time.perf_counter_ns
    ns = np.empty(count)
    for k in range(count):
        start = clock()
        ns[k] = clock() - start
    return float(np.percentile(ns, 50))


def us(ns):
    return ns / 1000.0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=None, help="a config (default: Panda's default, tvsmc config --robot)")
    ap.add_argument("--path", default="generated", choices=["generated", "numeric"])
    ap.add_argument("--ticks", type=int, default=4000)
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args(argv)

    if args.config:
        cfg = tvsmc.Config.from_file(args.config)
        name = args.config
    else:
        cfg = tvsmc.Config.for_robot(REPO / "robots" / "panda.urdf", "panda_link8")
        name = "Panda's default config (tvsmc config --robot robots/panda.urdf --tip panda_link8)"
    ctl = tvsmc.Controller(cfg, path=args.path)
    t, q, qd = inputs(cfg, args.ticks, args.path)
    qd_arg = None if ctl.observes else qd
    print(f"{name}: {ctl.n_joints} joints, {args.path} path, observer: {ctl.observes}; "
          f"{args.ticks} ticks x {args.rounds} rounds (+1 warm-up)")

    # Warm-up: caches, branch predictors, the allocator, the CPU's clock.
    ctl._time_steps(t, q, qd_arg)
    python_loop(ctl, t, q, qd)

    rows = []
    for r in range(args.rounds):
        rust = ctl._time_steps(t, q, qd_arg)
        py = python_loop(ctl, t, q, qd)
        rust_total = ctl._time_steps(t, q, qd_arg, per_step=False)[0] / args.ticks
        py_total = python_loop(ctl, t, q, qd, timed=False)[0] / args.ticks
        rows.append((rust, py, rust_total, py_total))
        p = lambda a, x: float(np.percentile(a, x))
        print(
            f"round {r + 1}: p50 Rust {us(p(rust, 50)):7.3f} µs  Python {us(p(py, 50)):7.3f} µs  "
            f"difference {us(p(py, 50) - p(rust, 50)):6.3f} µs   "
            f"(p10/p90 Rust {us(p(rust, 10)):.3f}/{us(p(rust, 90)):.3f}, "
            f"Python {us(p(py, 10)):.3f}/{us(p(py, 90)):.3f});  "
            f"untimed means Rust {us(rust_total):7.3f}  Python {us(py_total):7.3f}  "
            f"difference {us(py_total - rust_total):6.3f} µs"
        )
    diffs = [np.percentile(py, 50) - np.percentile(rust, 50) for rust, py, _, _ in rows]
    mean_diffs = [py_t - rust_t for _, _, rust_t, py_t in rows]
    all_rust = np.concatenate([r for r, _, _, _ in rows])
    all_py = np.concatenate([p for _, p, _, _ in rows])
    print(f"all rounds: p50 Rust step {us(np.percentile(all_rust, 50)):.3f} µs, "
          f"p50 compute {us(np.percentile(all_py, 50)):.3f} µs")
    print(f"overhead (median over rounds of p50 Python - p50 Rust): {us(statistics.median(diffs)):.3f} µs "
          f"(rounds: {', '.join(f'{us(d):.3f}' for d in diffs)})")
    print(f"overhead of the untimed means (median over rounds): {us(statistics.median(mean_diffs)):.3f} µs")
    print(f"clocks (not subtracted): Python perf_counter_ns pair p50 {us(python_clock_ns()):.3f} µs; "
          f"Rust Instant::now pair is inside the Rust p50 (compare the untimed means)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
