#!/usr/bin/env python3
"""Issue 25's sweep: every URDF of an installed `example-robot-data` (pip install
example-robot-data) through `tvsmc config --robot`, `tvsmc check` and a 2 s `tvsmc simulate`, on
the deepest chain of each file (the most movable joints from the root; ties: the first in the
file) and, where the file has one, the chain to its first link named like an arm's flange
(`FLANGE`), and writes the table docs/urdf_sweep.md. Not part of the Rust tests.

    cargo build --release && python3 tools/urdf_sweep.py [--tvsmc target/release/tvsmc]

A chain refused under `--inertia strict` for its inertials is tried again with `--inertia
balance` (the "balance" column). Mimic joints on the chain are refused by design; the refusal
names the last link before the first mimic joint, and that chain is run too (a row of its own,
"mimic hint"). A file whose deepest chain has no movable joint has nothing to control.
"""

import argparse
import glob
import os
import re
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


def tree(path):
    """(links, parent of each child link, the type of the joint above it)."""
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
    return links, parent, kind


def depth_of(parent, kind, link):
    """The number of movable joints from the root to `link`."""
    d, l, seen = 0, link, set()
    while l in parent and l not in seen:
        seen.add(l)
        d += kind[l] in MOVABLE
        l = parent[l]
    return d


def deepest_tip(path):
    """The link at the end of the chain with the most movable joints from the root."""
    links, parent, kind = tree(path)
    best, depth = None, -1
    for link in links:
        d = depth_of(parent, kind, link)
        if d > depth:
            best, depth = link, d
    return best, depth


# An arm's flange: the link a tool mounts on, by the names URDF files give it.
FLANGE = re.compile(r"(flange|tool0|_ee$|ee_link|end_effector|tool_link|gripper_base_link|link8$|(^|_)hand$)", re.I)


def flange_tip(path, deepest):
    """The first link (in file order) named like an arm's flange, other than `deepest`, with a
    movable joint between it and the root; None when the file has none."""
    links, parent, kind = tree(path)
    for link in links:
        if link != deepest and FLANGE.search(link) and depth_of(parent, kind, link) > 0:
            return link, depth_of(parent, kind, link)
    return None


MIMIC_HINT = re.compile(r'the chain to link "([^"]+)", before the first mimic joint')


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


def attempt(a, f, rel, tip, depth, tmp):
    """One chain through config (strict, then balance), check and simulate: its table row, and
    the tip the refusal names when it is refused for a mimic joint."""
    row = {"file": rel, "tip": tip, "n": depth}
    config = os.path.join(tmp, "c.toml")
    hint = None
    for rule in ["strict", "balance"]:
        code, out, err = run([a.tvsmc, "config", "--robot", f, "--tip", tip, "--inertia", rule])
        row[rule] = "opens" if code == 0 else "refused: " + reason(err)
        if code == 0:
            break
        found = MIMIC_HINT.search(err)
        if found:
            row["mimic"] = True
            hint = found.group(1)
            break
        if depth == 0:
            break
    if code != 0:
        return row, hint
    with open(config, "w") as fh:
        fh.write(out.replace("duration = 20.0", "duration = 2.0", 1))
    code, _, err = run([a.tvsmc, "check", "--config", config, "--samples", "5"])
    row["check"] = "ok" if code == 0 else reason(err)
    code, _, err = run([a.tvsmc, "simulate", "--config", config, "--out", os.path.join(tmp, "sim")])
    row["simulate"] = "ok" if code == 0 else reason(err)
    # The reference needing more torque than the limits allow is said before the run.
    needs = [l for l in err.splitlines() if l.startswith("warning") and "the reference needs" in l]
    if needs:
        row["simulate"] += " (" + needs[0].split(": ", 2)[-1].split(": the torque")[0] + ")"
    return row, hint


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
        if tip is None:
            rows.append({"file": rel, "tip": None, "n": 0, "strict": "refused: no <link>"})
            continue
        row, hint = attempt(a, f, rel, tip, depth, tmp)
        rows.append(row)
        print(rel, row.get("check"), row.get("simulate"), file=sys.stderr)
        if hint:
            _, parent, kind = tree(f)
            extra, _ = attempt(a, f, rel, hint, depth_of(parent, kind, hint), tmp)
            extra["hint"] = True
            rows.append(extra)
            print(rel, "hint", hint, extra.get("check"), extra.get("simulate"), file=sys.stderr)
        flange = flange_tip(f, tip)
        if flange and flange[0] != hint:
            extra, _ = attempt(a, f, rel, flange[0], flange[1], tmp)
            extra["flange"] = True
            rows.append(extra)
            print(rel, "flange", flange[0], extra.get("check"), extra.get("simulate"), file=sys.stderr)
    files_n = len(files)
    # The chains the goal is about: a movable joint, no mimic joint (flanges included).
    chains = [r for r in rows if r["n"] > 0 and not r.get("mimic")]
    strict = sum(1 for r in chains if r["strict"] == "opens")
    opened = sum(1 for r in chains if "check" in r)
    checked = sum(1 for r in chains if r.get("check") == "ok")
    simulated = sum(1 for r in chains if r.get("simulate", "").startswith("ok"))
    mimic = sum(1 for r in rows if r.get("mimic"))
    empty = sum(1 for r in rows if r["n"] == 0)
    with open(a.out, "w") as fh:
        fh.write(
            "# The URDF sweep (issue 25)\n\n"
            "Written by `tools/urdf_sweep.py` (example-robot-data from PyPI; the deepest chain of each "
            "file and, where the file has one, the chain to the first link named like an arm's flange "
            "(`tool0`, `flange`, `ee_link`, `*_tool_link`, `*_hand`, …; marked \"flange\"); `tvsmc "
            "config --robot F --tip T`, with `--inertia balance` when strict refuses, then `check "
            "--samples 5` and a 2 s `simulate`; a chain refused for a mimic joint is followed by a row "
            "for the tip its message names, marked \"mimic hint\"). Rerun it after a change to the "
            "URDF reader or the chain code.\n\n"
            f"{files_n} files: {mimic} deepest chains hold a mimic joint (refused by design, their hints "
            f"run), {empty} have no movable joint. Of the other {len(chains)} chains (hints and flanges "
            "included): "
            f"{strict} open as they are, {opened} with `balance`; {checked} check, {simulated} "
            "simulate.\n\n"
            "| file | tip | joints | strict | balance | check | simulate |\n"
            "|---|---|---:|---|---|---|---|\n"
        )
        for r in rows:
            tip = f"`{r['tip']}`" + (" (mimic hint)" if r.get("hint") else "")
            tip += " (flange)" if r.get("flange") else ""
            fh.write(
                f"| `{r['file']}` | {tip} | {r['n']} | {r['strict']} | {r.get('balance', '')} | "
                f"{r.get('check', '')} | {r.get('simulate', '')} |\n"
            )
    print(f"wrote {a.out}: {files_n} files, {len(chains)} chains, {strict} strict, {opened} balance, "
          f"{checked} check, {simulated} simulate", file=sys.stderr)


if __name__ == "__main__":
    main()
