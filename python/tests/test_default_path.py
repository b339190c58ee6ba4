"""Without `path`, every function follows the config's `[scenario] path`, as the CLI's `--path`
defaults to it: the arm's default is the generated path, a robot's the numeric one."""

import numpy as np
import pytest

import tvsmc
from test_gains import cli_table, flat

TIMES = ["--from", "0", "--to", "1", "--step", "0.25"]


def cli_default(cli, tmp_path, cfg):
    """`tvsmc gains` on `cfg` without `--path`."""
    path = tmp_path / "c.toml"
    path.write_text(cfg.to_toml())
    p = cli("gains", "--config", path, *TIMES)
    lines = p.stdout.splitlines()
    return np.array([[float(x) for x in line.split(",")] for line in lines[1:]])


@pytest.mark.parametrize("scenario", [None, "numeric", "generated"])
def test_the_arm_follows_its_scenario_path(cli, tmp_path, scenario):
    cfg = tvsmc.Config.default()
    if scenario is not None:
        cfg["scenario.path"] = scenario
    expected = scenario or "generated"
    assert tvsmc.Controller(cfg).path == expected
    assert tvsmc.Controller(cfg, path=None).path == expected
    rows = cli_default(cli, tmp_path, cfg)
    g = tvsmc.gains(cfg, rows[:, 0])
    np.testing.assert_array_equal(flat(g, 4, 2), rows)
    explicit = tvsmc.gains(cfg, rows[:, 0], path=expected)
    for name in ["xs", "us", "A", "B", "T", "D", "Lambda"]:
        np.testing.assert_array_equal(g[name], explicit[name])


def test_the_numeric_and_generated_gains_differ_in_the_last_bits():
    # What makes the comparisons above tell the two paths apart.
    cfg = tvsmc.Config.default()
    t = np.linspace(0.0, 1.0, 5)
    a, b = (tvsmc.gains(cfg, t, path=p) for p in ["numeric", "generated"])
    assert any(not np.array_equal(a[k], b[k]) for k in ["A", "T", "D"])


def test_a_robot_follows_its_scenario_path(cli):
    cfg = tvsmc.Config.from_file("configs/panda-joint-sine.toml")
    assert tvsmc.Controller(cfg).path == "numeric"
    cfg["scenario.path"] = "generated"
    if "panda" not in tvsmc.COMPILED_ROBOTS:
        with pytest.raises(ValueError, match='path="generated": no generated controller'):
            tvsmc.Controller(cfg)
        return
    assert tvsmc.Controller(cfg).path == "generated"
    p = cli("gains", "--path", "generated", "--config", "configs/panda-joint-sine.toml", "--to", "0", ok=False)
    if p.returncode != 0:
        assert "no generated controller for this robot is compiled in" in p.stderr, p.stderr
        pytest.skip("the CLI was built without `--features shipped-robots`: no `tvsmc gains --path generated` for Panda")
    _, rows = cli_table(cli, "configs/panda-joint-sine.toml", *TIMES, path="generated")
    g = tvsmc.gains(cfg, rows[:, 0])
    np.testing.assert_array_equal(flat(g, 14, 7), rows)
    # simulate: the generated path's run to the last bit, not the numeric one's.
    cfg["simulation.duration"] = 0.05
    runs = {p: tvsmc.simulate(cfg, path=p) for p in [None, "generated", "numeric"]}
    columns = [k for k in runs[None] if k != "summary"]
    assert all(np.array_equal(runs[None][k], runs["generated"][k]) for k in columns)
    assert not all(np.array_equal(runs[None][k], runs["numeric"][k]) for k in columns)
