"""tvsmc.gains against `tvsmc gains --path numeric|generated` (CSV, shortest round-trip f64)."""


import numpy as np
import pytest

import tvsmc


def cli_table(cli, config, *args, path="numeric"):
    p = cli("gains", "--path", path, *(["--config", config] if config else []), *args)
    lines = p.stdout.splitlines()
    header = lines[0].split(",")
    rows = np.array([[float(x) for x in line.split(",")] for line in lines[1:]])
    return header, rows


def flat(g, n, m):
    """The dict's arrays as the CSV's columns, row-major."""
    k = len(g["t"])
    parts = [g["t"][:, None]] + [g[name].reshape(k, -1) for name in ["xs", "us", "A", "B", "T", "D", "Lambda"]]
    return np.hstack(parts)


@pytest.mark.parametrize("path", ["numeric", "generated"])
@pytest.mark.parametrize(
    "config, n",
    [(None, 2), ("configs/s2-pp-dsmc.toml", 2), ("configs/panda-joint-sine.toml", 7), ("configs/ur5-joint-sine.toml", 6)],
)
def test_gains_equal_the_cli(cli, config, n, path):
    cfg = tvsmc.Config.from_file(config) if config else tvsmc.Config.default()
    if path == "generated" and n > 2:
        p = cli("gains", "--path", "generated", "--config", config, "--to", "0", ok=False)
        if p.returncode != 0:
            assert "no generated controller for this robot is compiled in" in p.stderr, p.stderr
            pytest.skip("the CLI was built without `--features shipped-robots`: no `tvsmc gains --path generated` for robots")
    header, rows = cli_table(cli, config, "--from", "0", "--to", "3", "--step", "0.25", path=path)
    g = tvsmc.gains(cfg, rows[:, 0], path=path)
    N = 2 * n
    shapes = {
        "xs": (N,), "us": (n,), "A": (N, N), "B": (N, n), "T": (N, N), "D": (n, N), "Lambda": (n, n),
    }
    for name, shape in shapes.items():
        assert g[name].shape == (len(rows),) + shape and g[name].dtype == np.float64
    assert flat(g, N, n).shape == rows.shape
    # The same code and the CLI's shortest round-trip output: equal to the last bit.
    np.testing.assert_array_equal(flat(g, N, n), rows)
    assert header[1 + N + n + N * N] == "B_0_0"


def test_times_forms_and_errors():
    cfg = tvsmc.Config.default()
    one = tvsmc.gains(cfg, 0.5)
    assert one["A"].shape == (1, 4, 4)
    np.testing.assert_array_equal(tvsmc.gains(cfg, [0.5])["T"], one["T"])
    strided = np.array([0.0, 9.0, 0.5])[::2]
    np.testing.assert_array_equal(tvsmc.gains(cfg, strided)["T"][1], one["T"][0])
    assert tvsmc.gains(cfg, [])["A"].shape == (0, 4, 4)
    with pytest.raises(ValueError, match=r"times\[1\]: must be a finite number"):
        tvsmc.gains(cfg, [0.0, np.nan])
    with pytest.raises(ValueError, match=r"times: expected a 1-D array of shape \(k,\), got shape \(2, 2\)"):
        tvsmc.gains(cfg, np.zeros((2, 2)))
    with pytest.raises(ValueError, match="times: .*int64"):
        tvsmc.gains(cfg, np.arange(3))
    with pytest.raises(TypeError, match="times"):
        tvsmc.gains(cfg, "0 1 2")
    with pytest.raises(TypeError, match="config"):
        tvsmc.gains({"sliding": {}}, [0.0])
    with pytest.raises(ValueError, match="path: `fast`"):
        tvsmc.gains(cfg, [0.0], path="fast")


def test_gains_release_the_gil(gil_watch):
    cfg = tvsmc.Config.from_file("configs/panda-joint-sine.toml")
    times = np.linspace(0.0, 10.0, 4000)
    g, elapsed, gap = gil_watch(lambda: tvsmc.gains(cfg, times))
    assert g["A"].shape == (4000, 14, 14)
    assert elapsed < 0.2 or gap < 0.5 * elapsed, (elapsed, gap)
