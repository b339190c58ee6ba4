#!/usr/bin/env python3
"""Reference values of the rigid-body dynamics of the shipped robots, from Pinocchio.

    pip install pin==4.1.0
    python3 tools/pinocchio_fixtures.py        # writes core/tests/data/pinocchio/{panda,ur5}.json

For each robot: Pinocchio's model of robots/<name>.urdf (fixed base), reduced to the chain from
the root link to the tip link (every joint off that chain locked at q = 0, as tvsmc does), and

- "links": per movable joint, as Pinocchio holds it: the joint placement in the previous joint's
  frame, the joint axis in its own frame (from the motion subspace S), and the body inertia in the
  joint frame (mass, centre of mass, inertia about the centre of mass); "tip_placement": the tip
  frame in the last joint's frame; "gravity";
- "states": 24 random states (seeded; q uniform within the position limits, v and a uniform in
  [-2, 2]) with M(q) (crba, symmetrized), tau = rnea(q, v, a), dtau_dq and dtau_dv
  (computeRNEADerivatives) and the tip position (framesForwardKinematics).

The Rust tests read these files; they do not need Python. Values are written with repr (shortest
round-trip), so the files are exact.
"""
import hashlib
import json
import pathlib

import numpy as np
import pinocchio as pin

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "core" / "tests" / "data" / "pinocchio"
ROBOTS = {"panda": "panda_link8", "ur5": "tool0"}
STATES = 24


def mat(m):
    return [[float(x) for x in row] for row in np.asarray(m)]


def vec(v):
    return [float(x) for x in np.asarray(v).ravel()]


def placement(p):
    return {"rotation": mat(p.rotation), "translation": vec(p.translation)}


def fixture(name, tip):
    path = ROOT / "robots" / f"{name}.urdf"
    text = path.read_bytes()
    full = pin.buildModelFromUrdf(str(path))
    tip_id = full.getFrameId(tip)
    chain = set(full.supports[full.frames[tip_id].parentJoint])
    locked = [j for j in range(1, full.njoints) if j not in chain]
    model = pin.buildReducedModel(full, locked, pin.neutral(full))
    data = model.createData()
    tip_id = model.getFrameId(tip)
    links = []
    q0 = pin.neutral(model)
    pin.forwardKinematics(model, data, q0)
    for j in range(1, model.njoints):
        jm = model.joints[j]
        assert jm.nq == 1 and jm.nv == 1, f"{model.names[j]}: only 1-dof joints"
        s = np.asarray(data.joints[j].S).ravel()  # (linear, angular)
        lin, ang = s[:3], s[3:]
        kind = "revolute" if np.linalg.norm(ang) > 0.5 else "prismatic"
        axis = ang if kind == "revolute" else lin
        inertia = model.inertias[j]
        links.append({
            "joint": model.names[j],
            "kind": kind,
            "placement": placement(model.jointPlacements[j]),
            "axis": vec(axis),
            "mass": float(inertia.mass),
            "com": vec(inertia.lever),
            "inertia": mat(inertia.inertia),
        })
    frame = model.frames[tip_id]
    assert frame.parentJoint == model.njoints - 1, "the tip hangs from the last joint"
    rng = np.random.default_rng(20261216)
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    states = []
    for _ in range(STATES):
        q = lo + (hi - lo) * rng.random(model.nq)
        v = rng.uniform(-2.0, 2.0, model.nv)
        a = rng.uniform(-2.0, 2.0, model.nv)
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        tau = pin.rnea(model, data, q, v, a)
        dq, dv, _ = pin.computeRNEADerivatives(model, data, q, v, a)
        pin.framesForwardKinematics(model, data, q)
        states.append({
            "q": vec(q), "v": vec(v), "a": vec(a), "tau": vec(tau), "M": mat(m),
            "dtau_dq": mat(dq), "dtau_dv": mat(dv),
            "tip_position": vec(data.oMf[tip_id].translation),
        })
    return {
        "robot": name,
        "urdf": f"robots/{name}.urdf",
        "urdf_sha256": hashlib.sha256(text).hexdigest(),
        "pinocchio": pin.__version__,
        "tip": tip,
        "locked": [full.names[j] for j in locked],
        "gravity": vec(model.gravity.linear),
        "links": links,
        "tip_placement": placement(frame.placement),
        "armature": vec(np.zeros(model.nv)),
        "states": states,
    }


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    for name, tip in ROBOTS.items():
        f = fixture(name, tip)
        (OUT / f"{name}.json").write_text(json.dumps(f, indent=1) + "\n")
        print(f"{name}: n = {len(f['links'])}, locked {f['locked']}, {len(f['states'])} states")


if __name__ == "__main__":
    main()
