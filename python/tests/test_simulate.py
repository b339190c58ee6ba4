"""tvsmc.simulate against `tvsmc simulate --path numeric|generated` (trajectory.csv and summary.csv,
shortest round-trip f64: equal to the last bit). The runs are shortened: the package's tests run
on its dev build (opt-level 0), where Panda simulates about 4x slower than real time."""

import csv
import math

import numpy as np
import pytest

import tvsmc


def cli_run(cli, tmp_path, cfg, gain_path="numeric"):
    path = tmp_path / "config.toml"
    path.write_text(cfg.to_toml())
    out = tmp_path / "out"
    cli("simulate", "--config", path, "--out", out, "--path", gain_path)
    with open(out / "trajectory.csv") as f:
        rows = list(csv.reader(f))
    with open(out / "summary.csv") as f:
        summary = list(csv.reader(f))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]]), summary


def same(a, b):
    return a == b or (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b))


@pytest.mark.parametrize(
    "config, duration, path",
    [
        ("configs/s2-pp-dsmc.toml", 2.5, "numeric"),  # metrics over t >= 2 s: a 0.5 s window
        ("configs/s3-pp-dsmc-dist.toml", 2.2, "numeric"),  # a disturbance
        ("configs/ur5-joint-sine.toml", 0.3, "numeric"),  # a robot (empty window: NaN metrics)
        ("configs/s3-pp-dsmc-dist.toml", 2.2, "generated"),  # the arm's compiled-in gains
        ("configs/ur5-joint-sine.toml", 0.3, "generated"),  # and the gains and plant of UR5's
    ],
)
def test_simulate_equals_the_cli(cli, tmp_path, repo, config, duration, path):
    cfg = tvsmc.Config.from_file(config)
    cfg["simulation.duration"] = duration
    if cfg.kind == "robot":  # the text works from any directory
        cfg["robot.urdf"] = str(repo / "configs" / cfg["robot.urdf"])
        if path == "generated":
            p = cli("gains", "--path", "generated", "--config", config, "--to", "0", ok=False)
            if p.returncode != 0:
                pytest.skip("the CLI was built without `--features shipped-robots`")
    header, rows, summary = cli_run(cli, tmp_path, cfg, path)
    r = tvsmc.simulate(cfg, path=path)
    assert list(r) == header + ["summary"]
    for j, name in enumerate(header):
        assert r[name].dtype == np.float64 and r[name].shape == (len(rows),)
        np.testing.assert_array_equal(r[name], rows[:, j], err_msg=name)
    s = r["summary"]
    assert list(s) == summary[0]
    assert s["scenario"] == summary[1][0] and isinstance(s["samples"], int)
    for k, v in zip(summary[0][1:], summary[1][1:]):
        assert same(s[k], int(v) if k == "samples" or k.startswith("clipped") else float(v)), k


def test_simulate_errors_are_the_cli_messages(cli, tmp_path):
    cfg = tvsmc.Config.from_file("configs/s2-pp-dsmc.toml")
    cfg["simulation.duration"] = 1.0
    # 200 N m on joint 2 from t = 0.2 s: the run diverges (the config validates).
    cfg["disturbance"] = [{"kind": "step", "amplitude": [0.0, 200.0], "start": 0.2}]
    path = tmp_path / "bad.toml"
    path.write_text(cfg.to_toml())
    p = cli("simulate", "--config", path, "--out", tmp_path / "out", "--path", "numeric", ok=False)
    assert p.returncode != 0
    message = p.stderr.strip().removeprefix("error: ")
    assert message.startswith("s2-pp-dsmc: simulation diverged at t = 0.2"), message
    with pytest.raises(RuntimeError) as e:
        tvsmc.simulate(cfg)
    assert str(e.value) == message
    with pytest.raises(TypeError, match="config: expected a tvsmc.Config, got str"):
        tvsmc.simulate("configs/s2-pp-dsmc.toml")
    with pytest.raises(ValueError, match="path: `fast`"):
        tvsmc.simulate(cfg, path="fast")


def test_simulate_releases_the_gil(gil_watch):
    cfg = tvsmc.Config.from_file("configs/s2-pp-dsmc.toml")
    cfg["simulation.duration"] = 3.0
    r, elapsed, gap = gil_watch(lambda: tvsmc.simulate(cfg))
    assert len(r["t"]) == 3001
    assert elapsed < 0.2 or gap < 0.5 * elapsed, (elapsed, gap)
