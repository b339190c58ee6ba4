#!/usr/bin/env python3
"""Issue 21's goal figures from a `tvsmc study` output directory (its runs.csv): for the
recommended law (`pp_super_twisting`, and `pp_super_twisting+eso` when the study ran both
sensings), against PID and the least-chattering baseline on the same sensing:

- median RMS error over PID's (goal <= 0.5x);
- the share of paired runs in which it beats PID on RMS error (goal >= 90 %; a diverged run
  loses);
- median chattering over the least-chattering baseline's, each median over the runs that did not
  diverge (goal <= 1.5x);
- p95 clipped joint-ticks and the number of diverged runs.

    tvsmc study --config configs/panda-study.toml --runs 100 --out out/study-panda
    python3 tools/study_goals.py out/study-panda
"""

import csv
import statistics
import sys


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    rows = list(csv.DictReader(open(f"{sys.argv[1]}/runs.csv")))
    by = {}
    for r in rows:
        by.setdefault(r["law"], {})[r["run"]] = r

    def value(r, key):
        return float(r[key]) if r[key] != "" else float("inf")

    def median(law, key):
        return statistics.median(value(r, key) for r in by[law].values() if r[key] != "")

    for suffix in ["", "+eso"]:
        law, pid = "pp_super_twisting" + suffix, "pid" + suffix
        if law not in by:
            continue
        runs = by[law]
        wins = sum(value(runs[k], "rms_error") < value(by[pid][k], "rms_error") for k in runs)
        baselines = [b + suffix for b in ("computed_torque", "slotine_li", "pid") if b + suffix in by]
        least = min(baselines, key=lambda b: median(b, "chattering"))
        clipped = sorted(value(r, "clipped_ticks") for r in runs.values())
        p95 = clipped[min(len(clipped) - 1, int(0.95 * len(clipped)) - 1)]
        diverged = sum(r["diverged"] == "true" for r in runs.values())
        print(
            f"{law}: RMS {median(law, 'rms_error'):.4g} / {median(pid, 'rms_error'):.4g} mm = "
            f"{median(law, 'rms_error') / median(pid, 'rms_error'):.3f}x PID; beats PID in "
            f"{100 * wins / len(runs):.0f} % of {len(runs)} runs; chattering "
            f"{median(law, 'chattering'):.4g} / {median(least, 'chattering'):.4g} ({least}) = "
            f"{median(law, 'chattering') / median(least, 'chattering'):.2f}x; p95 clipped "
            f"{p95:g} ticks; {diverged} diverged"
        )


if __name__ == "__main__":
    main()
