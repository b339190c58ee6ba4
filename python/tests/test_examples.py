"""The Python examples run (shortened); the MuJoCo one only where mujoco is installed."""

import subprocess
import sys

import pytest


def run(repo, *args):
    p = subprocess.run([sys.executable, *map(str, args)], cwd=repo, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_quickstart(repo, tmp_path):
    out = run(repo, "examples/python/quickstart.py", "--duration", "0.5",
              "--out", tmp_path / "tip.png")
    assert "gains at 11 times: T (11, 4, 4)" in out and "simulated 0.5 s (501 ticks)" in out
    try:
        import matplotlib  # noqa: F401
        assert (tmp_path / "tip.png").exists()
    except ImportError:
        assert "matplotlib is not installed" in out


def test_mujoco_inprocess_equals_the_pipe(repo, cli):
    pytest.importorskip("mujoco")
    binary = cli("--version").args[0]
    out = run(repo, "examples/python/mujoco_inprocess.py", "--config",
              "configs/panda-joint-sine.toml", "--duration", "0.05", "--compare-pipe",
              "--tvsmc", binary)
    assert "speed-up of the control loop" in out and "(torques identical)" in out, out
