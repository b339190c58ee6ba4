#!/usr/bin/env python3
"""Copies the shipped example robots into robots/ from the PyPI package example-robot-data.

    pip install example-robot-data==6.0.0
    python3 tools/fetch_robots.py

Each URDF is copied with its <visual> and <collision> elements removed (they only reference
meshes, which are not shipped); every other byte, every <inertial>, <joint>, <limit> and
<dynamics> included, is kept exactly. The licence notices of the package and of the Panda
description are copied beside them.
"""
import pathlib
import re
import shutil
import sys
import sysconfig

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "robots"
SHARE = pathlib.Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share" / "example-robot-data"
ROBOTS = {
    "panda.urdf": "robots/panda_description/urdf/panda.urdf",
    "ur5.urdf": "robots/ur_description/urdf/ur5_robot.urdf",
}
LICENSES = {
    "LICENSE-panda_description": "robots/panda_description/LICENSE",
}
# A whole <visual>…</visual> or <collision>…</collision> element with the whitespace before it.
STRIP = re.compile(r"[ \t]*<(visual|collision)\b.*?</\1>[ \t]*\n?", re.S)


def main():
    if not SHARE.is_dir():
        sys.exit(f"example-robot-data not found at {SHARE}: pip install example-robot-data==6.0.0")
    OUT.mkdir(exist_ok=True)
    for name, rel in ROBOTS.items():
        text = (SHARE / rel).read_text()
        stripped = STRIP.sub("", text)
        header = f"<!-- {rel} of example-robot-data 6.0.0 (BSD-2-Clause, see robots/README.md), <visual> and <collision> removed by tools/fetch_robots.py -->\n"
        if stripped.startswith("<?xml"):
            first, rest = stripped.split("\n", 1)
            stripped = first + "\n" + header + rest
        else:
            stripped = header + stripped
        (OUT / name).write_text(stripped)
        print(f"robots/{name}: {len(text)} -> {len(stripped)} bytes")
    dist = next(pathlib.Path(sysconfig.get_paths()["purelib"]).glob("example_robot_data-*.dist-info"))
    shutil.copy(dist / "licenses" / "LICENSE", OUT / "LICENSE-example-robot-data")
    for name, rel in LICENSES.items():
        shutil.copy(SHARE / rel, OUT / name)


if __name__ == "__main__":
    main()
