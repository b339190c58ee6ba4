#!/usr/bin/env python3
"""Co-simulation: the `tvsmc serve` controller against MuJoCo's model of the same URDF.

    pip install mujoco==3.* numpy
    cargo build --release
    python3 examples/mujoco_cosim.py --config configs/panda-joint-sine.toml \
        [--duration 10] [--payload 0.5] [--friction 1.0] [--disturbance 1.0] \
        [--counts 4096] [--rates backward|none] [--delay] [--law pid]

Not part of the test suite: an independent plant for the controller tvsmc builds. MuJoCo loads
the URDF the config names (the shipped ones carry no meshes); the joints off the chain (Panda's
fingers) are removed with their equality constraints, so their links weld to the hand as tvsmc
locks them. The script then

- reads the reference x*(t) on the control grid from `tvsmc gains` (columns xs_0..xs_{2n-1});
- starts `tvsmc serve --config C` and, every control period (1 ms), sends `t q_1..q_n qd_1..qd_n`
  and applies the answered `tau_1..tau_n` (held), integrating MuJoCo with RK4 at 0.1 ms;
- measures as a robot driver would, when asked: the angles through an encoder of `--counts`
  counts per revolution, the rates by backward difference of those angles (`--rates backward`,
  the default) or none at all (`--rates none`: lines `t q_1..q_n`, for a config with an
  observer), and with `--delay` the torque applied one control period late;
- runs the config's law, or another of tvsmc's (`--law pid`: PID with gravity compensation, the
  baseline an engineer would keep) on the same sensing, by a copy of the config;
- gives MuJoCo's joints the config's armature (`[plant]`, else `[robot]`) and Coulomb friction
  (`[plant] coulomb`, or `--friction` N·m, as MuJoCo's `frictionloss`) besides the URDF damping;
- adds what the controller does not know: a `--payload` (kg) at the tip body and an input
  disturbance (`--disturbance` scales a step of 2 % of the effort limits from 2 s plus a 0.5 Hz
  sine of 1 %);
- prints the RMS and max joint error (rad), tip error (mm) and the torque's total variation
  (N·m/s, summed over the joints) over t ≥ 2 s.
"""
import argparse
import csv
import io
import pathlib
import re
import subprocess
import sys
import tempfile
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


def with_law(config, law):
    """A copy of the config file's text (same directory: relative paths hold) with `[sliding]
    law = law`."""
    text = pathlib.Path(config).read_text()
    m = re.search(r"^\[sliding\][^\n]*\n", text, re.M)
    if m is None:
        text += f'\n[sliding]\nlaw = "{law}"\n'
    else:
        end = re.search(r"^\[", text[m.end():], re.M)
        stop = m.end() + (end.start() if end else len(text) - m.end())
        body = re.sub(r'^law\s*=.*$', "", text[m.end():stop], flags=re.M)
        text = text[:m.end()] + f'law = "{law}"\n' + body + text[stop:]
    f = tempfile.NamedTemporaryFile("w", suffix=".toml", dir=pathlib.Path(config).parent,
                                    delete=False)
    f.write(text)
    f.close()
    return f.name


def quantize(q, counts):
    if counts == 0:
        return q
    step = 2 * np.pi / counts
    return np.round(q / step) * step


def arguments(description):
    """The co-simulation's options (the plant, sensing and law), shared with
    examples/python/mujoco_inprocess.py."""
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--config", required=True)
    p.add_argument("--tvsmc", default=str(ROOT / "target" / "release" / "tvsmc"),
                   help="the CLI (tvsmc serve)")
    p.add_argument("--duration", type=float, default=10.0)
    p.add_argument("--payload", type=float, default=0.0, help="kg at the tip body")
    p.add_argument("--friction", type=float, default=None,
                   help="Coulomb friction of every joint, N m (default: the config's [plant] coulomb)")
    p.add_argument("--disturbance", type=float, default=0.0, help="scale of the input disturbance")
    p.add_argument("--counts", type=int, default=0, help="encoder counts per revolution (0: exact)")
    p.add_argument("--rates", choices=["backward", "none"], default="backward",
                   help="rates given to the controller: backward difference of the measured "
                        "angles, or none")
    p.add_argument("--delay", action="store_true", help="apply the torque one period late")
    p.add_argument("--law", default=None, help="run this law of tvsmc instead of the config's")
    return p


def main():
    a = arguments(__doc__.splitlines()[0]).parse_args()
    config = with_law(a.config, a.law) if a.law else a.config
    try:
        run(a, config)
    finally:
        if a.law:
            pathlib.Path(config).unlink()


def run(a, config):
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
    ref = reference(a.tvsmc, config, a.duration)
    effort = urdf_effort(urdf, [model.joint(i).name for i in range(model.njnt)])
    tip_id = model.body(tip).id

    data.qpos[:] = ref[0, 1:1 + n]
    data.qvel[:] = ref[0, 1 + n:1 + 2 * n]
    mujoco.mj_forward(model, data)
    ctrl = subprocess.Popen([a.tvsmc, "serve", "--config", config, "--path", "numeric"],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)
    substeps = int(round(1e-3 / model.opt.timestep))
    q_err, tip_err, tv = [], [], 0.0
    kin = mujoco.MjData(model)
    q_prev = quantize(data.qpos.copy(), a.counts)
    tau_prev, held = None, np.zeros(n)
    for k in range(len(ref)):
        t = ref[k, 0]
        q = quantize(data.qpos.copy(), a.counts)
        qd = (q - q_prev) / 1e-3 if a.counts else data.qvel.copy()
        q_prev = q
        values = [t, *q] if a.rates == "none" else [t, *q, *qd]
        line = " ".join(repr(float(v)) for v in values)
        ctrl.stdin.write(line + "\n")
        answer = ctrl.stdout.readline().split()
        if len(answer) != 2 * n:
            sys.exit(f"serve answered {answer!r} at t = {t}")
        tau = np.array([float(v) for v in answer[:n]])
        if t >= 2.0 and tau_prev is not None:
            tv += np.abs(tau - tau_prev).sum()
        tau_prev = tau
        if a.delay:
            tau, held = held, tau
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
          f"Coulomb friction {friction} N m, armature {armature}, disturbance ×{a.disturbance}, "
          f"encoder {a.counts or 'exact'}, rates {a.rates}, delay {a.delay}, law {a.law or 'config'}")
    if len(q_err) == 0:
        print("no errors measured: the run ends before t = 2 s")
        return
    print(f"joint error RMS {np.sqrt((q_err ** 2).mean()):.3e} rad, max {np.abs(q_err).max():.3e} rad")
    print(f"tip error RMS {np.sqrt((tip_err ** 2).mean()):.4f} mm, max {tip_err.max():.4f} mm")
    print(f"torque total variation {tv / (a.duration - 2.0):.1f} N m/s (summed over joints)")


if __name__ == "__main__":
    main()
