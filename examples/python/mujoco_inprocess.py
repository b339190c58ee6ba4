#!/usr/bin/env python3
"""Co-simulation with the controller in-process: examples/mujoco_cosim.py (the `tvsmc serve`
controller against MuJoCo's model of the same URDF) with `tvsmc.Controller` stepped directly,
no pipe, no text; the same plant, sensing, disturbance and figures.

    pip install ./python mujoco==3.*     # the package in release (docs/python.md)
    python3 examples/python/mujoco_inprocess.py --config configs/panda-joint-sine.toml \
        [--duration 10] [--payload 0.5] [--friction 1.0] [--disturbance 1.0] \
        [--counts 4096] [--rates backward|none] [--delay] [--law pid] [--compare-pipe]

The reference x*(t) comes from `tvsmc.gains` instead of `tvsmc gains`, and a `--law` override
edits a copy of the config (`cfg["sliding.law"] = law`) instead of a temporary file. With
`--compare-pipe` the same run is made a second time with the controller behind `tvsmc serve
--path PATH` (`--path numeric|generated`, both controllers; `--tvsmc`, default
target/release/tvsmc, built with `--features shipped-robots` for the generated path), exactly as examples/mujoco_cosim.py
drives it, and the wall time of both control loops is printed (the figure of docs/python.md).
"""
import pathlib
import subprocess
import sys
import time

import mujoco
import numpy as np

import tvsmc

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples"))
from mujoco_cosim import arguments, load_model, quantize, urdf_effort  # noqa: E402  (the same plant)


class InProcess:
    """tvsmc.Controller: compute(t, q, qd) -> tau in-process."""

    def __init__(self, cfg, path):
        self.ctl = tvsmc.Controller(cfg, path=path)
        self.tau = np.empty(self.ctl.n_joints)

    def __call__(self, t, q, qd):
        return self.ctl.compute(t, q, qd, out=self.tau)

    def close(self):
        pass


class Pipe:
    """`tvsmc serve --path PATH` over a pipe, one text line per tick (mujoco_cosim.py)."""

    def __init__(self, tvsmc_bin, config_path, n, path):
        self.n = n
        self.p = subprocess.Popen([tvsmc_bin, "serve", "--config", str(config_path), "--path",
                                   path], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                  text=True, bufsize=1)

    def __call__(self, t, q, qd):
        values = [t, *q] if qd is None else [t, *q, *qd]
        self.p.stdin.write(" ".join(repr(float(v)) for v in values) + "\n")
        answer = self.p.stdout.readline().split()
        if len(answer) != 2 * self.n:
            sys.exit(f"serve answered {answer!r} at t = {t}")
        return np.array([float(v) for v in answer[:self.n]])

    def close(self):
        self.p.stdin.close()
        self.p.wait()


def run(a, cfg, model, ref, effort, controller):
    """The loop of mujoco_cosim.py; returns the errors over t >= 2 s, the torque's variation,
    the loop's wall time (s), every tick's torque and the time spent in the controller's calls
    (s; the rest of the loop is MuJoCo's and the sensing's)."""
    data = mujoco.MjData(model)
    n = model.nv
    tip_id = model.body(cfg["robot.tip"]).id
    data.qpos[:] = ref["xs"][0, :n]
    data.qvel[:] = ref["xs"][0, n:]
    mujoco.mj_forward(model, data)
    substeps = int(round(1e-3 / model.opt.timestep))
    q_err, tip_err, tv, taus = [], [], 0.0, []
    kin = mujoco.MjData(model)
    q_prev = quantize(data.qpos.copy(), a.counts)
    tau_prev, held = None, np.zeros(n)
    in_controller = 0.0
    start = time.perf_counter()
    for k, t in enumerate(ref["t"]):
        q = quantize(data.qpos.copy(), a.counts)
        qd = (q - q_prev) / 1e-3 if a.counts else data.qvel.copy()
        q_prev = q
        called = time.perf_counter()
        tau = controller(float(t), q, None if a.rates == "none" else qd).copy()
        in_controller += time.perf_counter() - called
        if t >= 2.0 and tau_prev is not None:
            tv += np.abs(tau - tau_prev).sum()
        tau_prev = tau
        taus.append(tau)
        if a.delay:
            tau, held = held, tau
        d = a.disturbance * (0.02 * effort * (t >= 2.0) + 0.01 * effort * np.sin(np.pi * t))
        data.qfrc_applied[:] = tau + d
        if t >= 2.0:
            q_err.append(data.qpos - ref["xs"][k, :n])
            kin.qpos[:] = ref["xs"][k, :n]
            mujoco.mj_kinematics(model, kin)
            tip_err.append(np.linalg.norm(data.xpos[tip_id] - kin.xpos[tip_id]) * 1e3)
        for _ in range(substeps):
            mujoco.mj_step(model, data)
    elapsed = time.perf_counter() - start
    controller.close()
    return np.array(q_err), np.array(tip_err), tv, elapsed, np.array(taus), in_controller


def report(label, a, q_err, tip_err, tv, elapsed, taus, in_controller):
    ticks = len(taus)
    print(f"[{label}] control loop {elapsed:.2f} s, {1e6 * elapsed / ticks:.1f} us per tick, "
          f"of which the controller's call {1e6 * in_controller / ticks:.1f} us")
    if len(q_err) == 0:
        print(f"[{label}] no errors measured: the run ends before t = 2 s")
        return
    print(f"[{label}] joint error RMS {np.sqrt((q_err ** 2).mean()):.3e} rad, "
          f"max {np.abs(q_err).max():.3e} rad")
    print(f"[{label}] tip error RMS {np.sqrt((tip_err ** 2).mean()):.4f} mm, "
          f"max {tip_err.max():.4f} mm")
    print(f"[{label}] torque total variation {tv / (a.duration - 2.0):.1f} N m/s "
          f"(summed over joints)")


def main():
    p = arguments(__doc__.splitlines()[0])
    p.add_argument("--compare-pipe", action="store_true",
                   help="run the same co-simulation through `tvsmc serve` too and time both loops")
    p.add_argument("--path", choices=["numeric", "generated"], default="numeric",
                   help="the gain path of both controllers (generated: Panda and UR5)")
    a = p.parse_args()

    cfg = tvsmc.Config.from_file(a.config)
    if a.law:
        cfg["sliding.law"] = a.law
    urdf = (pathlib.Path(cfg.base_dir) / cfg["robot.urdf"]).resolve()
    n_cfg = cfg.n_joints
    plant = cfg.get("plant", {})
    friction = [a.friction] * n_cfg if a.friction is not None else plant.get("coulomb", [0.0] * n_cfg)
    armature = plant.get("armature", cfg.get("robot.armature", [0.0] * n_cfg))
    model = load_model(urdf, cfg["robot.tip"], a.payload, friction, armature)
    effort = urdf_effort(urdf, [model.joint(i).name for i in range(model.njnt)])
    ref = tvsmc.gains(cfg, np.round(np.arange(0.0, a.duration + 5e-4, 1e-3), 12))

    print(f"robot {urdf.name} (n = {model.nv}), {a.duration} s, payload {a.payload} kg, "
          f"Coulomb friction {friction} N m, armature {armature}, disturbance ×{a.disturbance}, "
          f"encoder {a.counts or 'exact'}, rates {a.rates}, delay {a.delay}, law {a.law or 'config'}")
    inproc = run(a, cfg, model, ref, effort, InProcess(cfg, a.path))
    report("in-process", a, *inproc)
    if a.compare_pipe:
        path = pathlib.Path(a.config)
        if a.law:  # the edited copy, beside the original so that its relative paths hold
            path = path.with_name(f".{path.stem}-{a.law}.toml")
            path.write_text(cfg.to_toml())
        try:
            piped = run(a, cfg, model, ref, effort, Pipe(a.tvsmc, path, model.nv, a.path))
        finally:
            if a.law:
                path.unlink()
        report("serve pipe", a, *piped)
        diff = np.abs(inproc[4] - piped[4]).max()
        print(f"speed-up of the control loop: {piped[3] / inproc[3]:.2f}x "
              f"(torques {'identical' if diff == 0 else f'differ by up to {diff:.1e} N m'}); "
              f"of the controller's calls: {piped[5] / inproc[5]:.1f}x")


if __name__ == "__main__":
    main()
