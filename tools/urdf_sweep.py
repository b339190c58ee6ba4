#!/usr/bin/env python3
"""Issue 25's sweep: every URDF of an installed `example-robot-data` (pip install
example-robot-data) through `tvsmc config --robot`, `tvsmc check` and a 2 s `tvsmc simulate`, on
the deepest chain of each file (the most movable joints from the root; ties: the first in the
file), and writes the table docs/urdf_sweep.md. Not part of the Rust tests.

    cargo build --release && python3 tools/urdf_sweep.py [--tvsmc target/release/tvsmc]

A chain refused under `--inertia strict` for its inertials is tried again with `--inertia
balance` (the "balance" column). Mimic joints on the chain are refused by design.
"""

import argparse
import glob
import os
import site
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

MOVABLE = {"revolute", "continuous", "prismatic"}


def robots_dir():
    for p in site.getsitepackages() + [site.getusersitepackages()]:
        d = os.path.join(p, "cmeel.prefix", "share", "example-robot-data", "robots")
        if os.path.isdir(d):
            return d
    sys.exit("example-robot-data is not installed: pip install example-robot-data")


def deepest_tip(path):
    """The link at the end of the chain with the most movable joints from the root."""
    root = ET.parse(path).getroot()
    links = [l.get("name") for l in root.findall("link")]
    parent = {}
    kind = {}
    for j in root.findall("joint"):
        p, c = j.find("parent"), j.find("child")
        if p is None or c is None:
            continue
        parent[c.get("link")] = p.get("link")
        kind[c.get("link")] = j.get("type")
    best, depth = None, -1
    for link in links:
        d, l, seen = 0, link, set()
        while l in parent and l not in seen:
            seen.add(l)
            d += kind[l] in MOVABLE
            l = parent[l]
        if d > depth:
            best, depth = link, d
    return best, depth


def run(args, timeout=300):
    try:
        p = subprocess.run(args, capture_output=True, text=True, timeout=timeout)
        return p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired:
        return -1, "", "timeout"


BASE = ""


def reason(stderr):
    lines = [l for l in stderr.splitlines() if l.startswith("error")]
    text = (lines[0] if lines else stderr.strip().splitlines()[-1] if stderr.strip() else "")
    text = text.replace(BASE + os.sep, "").replace("|", "\\|")
    return text[:240] + ("…" if len(text) > 240 else "")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tvsmc", default="target/release/tvsmc")
    ap.add_argument("--out", default="docs/urdf_sweep.md")
    a = ap.parse_args()
    global BASE
    base = BASE = robots_dir()
    files = sorted(glob.glob(os.path.join(base, "**", "*.urdf"), recursive=True))
    rows = []
    tmp = tempfile.mkdtemp(prefix="urdf-sweep-")
    for f in files:
        rel = os.path.relpath(f, base)
        tip, depth = deepest_tip(f)
        row = {"file": rel, "tip": tip, "n": depth}
        if tip is None:
            row["strict"] = "refused: no <link>"
            rows.append(row)
            continue
        config = os.path.join(tmp, "c.toml")
        for rule in ["strict", "balance"]:
            code, out, err = run([a.tvsmc, "config", "--robot", f, "--tip", tip, "--inertia", rule])
            row[rule] = "opens" if code == 0 else "refused: " + reason(err)
            if code == 0:
                break
        if code != 0:
            rows.append(row)
            print(rel, "refused", file=sys.stderr)
            continue
        with open(config, "w") as fh:
            fh.write(out.replace("duration = 20.0", "duration = 2.0", 1))
        code, _, err = run([a.tvsmc, "check", "--config", config, "--samples", "5"])
        row["check"] = "ok" if code == 0 else reason(err)
        code, _, err = run([a.tvsmc, "simulate", "--config", config, "--out", os.path.join(tmp, "sim")])
        row["simulate"] = "ok" if code == 0 else reason(err)
        rows.append(row)
        print(rel, row.get("check"), row.get("simulate"), file=sys.stderr)
    opened = sum(1 for r in rows if "check" in r)
    strict = sum(1 for r in rows if r["strict"] == "opens")
    checked = sum(1 for r in rows if r.get("check") == "ok")
    simulated = sum(1 for r in rows if r.get("simulate") == "ok")
    with open(a.out, "w") as fh:
        fh.write(
            "# The URDF sweep (issue 25)\n\n"
            "Written by `tools/urdf_sweep.py` (example-robot-data from PyPI; the deepest chain of each "
            "file; `tvsmc config --robot F --tip T`, with `--inertia balance` when strict refuses, then "
            "`check --samples 5` and a 2 s `simulate`). Rerun it after a change to the URDF reader or "
            "the chain code.\n\n"
            f"{len(rows)} files: {strict} open as they are, {opened} with `balance`; "
            f"{checked} check, {simulated} simulate.\n\n"
            "| file | tip | joints | strict | balance | check | simulate |\n"
            "|---|---|---:|---|---|---|---|\n"
        )
        for r in rows:
            fh.write(
                f"| `{r['file']}` | `{r['tip']}` | {r['n']} | {r['strict']} | {r.get('balance', '')} | "
                f"{r.get('check', '')} | {r.get('simulate', '')} |\n"
            )
    print(f"wrote {a.out}: {len(rows)} files, {strict} strict, {opened} balance, {checked} check, "
          f"{simulated} simulate", file=sys.stderr)


if __name__ == "__main__":
    main()
