#!/usr/bin/env python3
"""Co-simulation: the `tvsmc serve` controller against MuJoCo's model of the same URDF.

    pip install mujoco==3.* numpy
    cargo build --release
    python3 examples/mujoco_cosim.py --config configs/panda-joint-sine.toml \
        [--duration 10] [--payload 0.5] [--friction 1.0] [--disturbance 1.0]

Not part of the test suite: an independent plant for the controller tvsmc builds. MuJoCo loads
the URDF the config names (the shipped ones carry no meshes); the joints off the chain (Panda's
fingers) are removed with their equality constraints, so their links weld to the hand as tvsmc
locks them. The script then

- reads the reference x*(t) on the control grid from `tvsmc gains` (columns xs_0..xs_{2n-1});
- starts `tvsmc serve --config C` and, every control period (1 ms), sends `t q_1..q_n qd_1..qd_n`
  and applies the answered `tau_1..tau_n` (held), integrating MuJoCo with RK4 at 0.1 ms;
- gives MuJoCo's joints the config's armature (`[plant]`, else `[robot]`) and Coulomb friction
  (`[plant] coulomb`, or `--friction` N·m, as MuJoCo's `frictionloss`) besides the URDF damping;
- adds what the controller does not know: a `--payload` (kg) at the tip body and an input
  disturbance (`--disturbance` scales a step of 2 % of the effort limits from 2 s plus a 0.5 Hz
  sine of 1 %);
- prints the RMS and max joint error (rad) and tip error (mm) over t ≥ 2 s.
"""
import argparse
import csv
import io
import pathlib
import subprocess
import sys
import tomllib

import mujoco
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent


def load_model(urdf, tip, payload, friction, armature):
    spec = mujoco.MjSpec.from_file(str(urdf))
    spec.compiler.fusestatic = False  # keep the tip body (joined by fixed joints) addressable
    for e in list(spec.equalities):
        spec.delete(e)
    chain = chain_joints(spec, tip)
    for j in list(spec.joints):
        if j.name not in chain:
            spec.delete(j)
    if payload > 0:
        body = spec.body(tip)
        extra = body.add_body(name="payload")
        extra.mass = payload
        extra.inertia = [1e-6, 1e-6, 1e-6]
    order = [j.name for j in spec.joints]
    for j in spec.joints:
        i = order.index(j.name)
        j.frictionloss = friction[i]
        j.armature = armature[i]
    model = spec.compile()
    model.opt.timestep = 1e-4
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    return model


def urdf_effort(urdf, names):
    """`<limit effort>` of each named joint (0 when absent)."""
    import xml.etree.ElementTree as ET
    joints = {j.get("name"): j for j in ET.parse(urdf).getroot().findall("joint")}
    lim = [joints[n].find("limit") for n in names]
    return np.array([float(l.get("effort", 0)) if l is not None else 0.0 for l in lim])


def chain_joints(spec, tip):
    """The joints on the path from the tip body to the root."""
    names = []
    body = spec.body(tip)
    while body is not None and body.name != "world":
        names += [j.name for j in body.joints]
        body = body.parent
    return set(names)


def reference(tvsmc, config, duration):
    out = subprocess.run(
        [tvsmc, "gains", "--config", config, "--path", "numeric", "--from", "0",
         "--to", str(duration), "--step", "0.001"],
        check=True, capture_output=True, text=True).stdout
    rows = list(csv.reader(io.StringIO(out)))
    head = rows[0]
    cols = [i for i, h in enumerate(head) if h.startswith("xs_")]
    return np.array([[float(r[0])] + [float(r[i]) for i in cols] for r in rows[1:]])


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--config", required=True)
    p.add_argument("--tvsmc", default=str(ROOT / "target" / "release" / "tvsmc"))
    p.add_argument("--duration", type=float, default=10.0)
    p.add_argument("--payload", type=float, default=0.0, help="kg at the tip body")
    p.add_argument("--friction", type=float, default=None,
                   help="Coulomb friction of every joint, N m (default: the config's [plant] coulomb)")
    p.add_argument("--disturbance", type=float, default=0.0, help="scale of the input disturbance")
    a = p.parse_args()

    cfg_path = pathlib.Path(a.config)
    cfg = tomllib.loads(cfg_path.read_text())
    urdf = (cfg_path.parent / cfg["robot"]["urdf"]).resolve()
    tip = cfg["robot"]["tip"]
    n_cfg = len(cfg["trajectory"].get("center", cfg["trajectory"].get("positions", [[0]])[0]))
    plant = cfg.get("plant", {})
    friction = [a.friction] * n_cfg if a.friction is not None else plant.get("coulomb", [0.0] * n_cfg)
    armature = plant.get("armature", cfg["robot"].get("armature", [0.0] * n_cfg))
    model = load_model(urdf, tip, a.payload, friction, armature)
    data = mujoco.MjData(model)
    n = model.nv
    ref = reference(a.tvsmc, a.config, a.duration)
    effort = urdf_effort(urdf, [model.joint(i).name for i in range(model.njnt)])
    tip_id = model.body(tip).id

    data.qpos[:] = ref[0, 1:1 + n]
    data.qvel[:] = ref[0, 1 + n:1 + 2 * n]
    mujoco.mj_forward(model, data)
    ctrl = subprocess.Popen([a.tvsmc, "serve", "--config", a.config, "--path", "numeric"],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)
    substeps = int(round(1e-3 / model.opt.timestep))
    q_err, tip_err = [], []
    kin = mujoco.MjData(model)
    for k in range(len(ref)):
        t = ref[k, 0]
        line = " ".join(repr(float(v)) for v in [t, *data.qpos, *data.qvel])
        ctrl.stdin.write(line + "\n")
        answer = ctrl.stdout.readline().split()
        if len(answer) != 2 * n:
            sys.exit(f"serve answered {answer!r} at t = {t}")
        tau = np.array([float(v) for v in answer[:n]])
        d = a.disturbance * (0.02 * effort * (t >= 2.0) + 0.01 * effort * np.sin(np.pi * t))
        data.qfrc_applied[:] = tau + d
        if t >= 2.0:
            q_err.append(data.qpos - ref[k, 1:1 + n])
            kin.qpos[:] = ref[k, 1:1 + n]
            mujoco.mj_kinematics(model, kin)
            tip_err.append(np.linalg.norm(data.xpos[tip_id] - kin.xpos[tip_id]) * 1e3)
        for _ in range(substeps):
            mujoco.mj_step(model, data)
    ctrl.stdin.close()
    ctrl.wait()
    q_err, tip_err = np.array(q_err), np.array(tip_err)
    print(f"robot {urdf.name} (n = {n}), {a.duration} s, payload {a.payload} kg, "
          f"Coulomb friction {friction} N m, armature {armature}, disturbance ×{a.disturbance}")
    print(f"joint error RMS {np.sqrt((q_err ** 2).mean()):.3e} rad, max {np.abs(q_err).max():.3e} rad")
    print(f"tip error RMS {np.sqrt((tip_err ** 2).mean()):.4f} mm, max {tip_err.max():.4f} mm")


if __name__ == "__main__":
    main()
