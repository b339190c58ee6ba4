"""Shared by the tests: the repository, the `tvsmc` CLI the package is compared against, and a
watch on whether a call releases the GIL.

The CLI is `$TVSMC_BIN` if set, else the repository's `target/debug/tvsmc` (CI builds it with
`cargo test --workspace` before pytest runs), built with `cargo build --bin tvsmc` if missing.
"""

import os
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]


def _binary() -> Path:
    env = os.environ.get("TVSMC_BIN")
    if env:
        return Path(env)
    path = REPO / "target" / "debug" / "tvsmc"
    if not path.exists():
        subprocess.run(["cargo", "build", "--bin", "tvsmc"], cwd=REPO, check=True)
    return path


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI in the repository: cli(*args, input=None, ok=True) -> CompletedProcess."""
    binary = _binary()

    def run(*args, input=None, ok=True):
        p = subprocess.run(
            [str(binary), *map(str, args)],
            cwd=REPO,
            input=input,
            capture_output=True,
            text=True,
        )
        if ok:
            assert p.returncode == 0, p.stderr
        return p

    return run


@pytest.fixture(autouse=True)
def _in_repo(monkeypatch):
    # Relative paths (robots/panda.urdf) as the CLI sees them.
    monkeypatch.chdir(REPO)


@pytest.fixture(scope="session")
def gil_watch():
    """gil_watch(call) -> (its result, wall time, largest gap): `call` runs on a thread while this
    one wakes every millisecond; had the call held the GIL, the gap would be the whole call."""

    def watch(call):
        done, stamps = [], []
        worker = threading.Thread(target=lambda: done.append(call()))
        start = time.perf_counter()
        worker.start()
        while worker.is_alive():
            stamps.append(time.perf_counter())
            time.sleep(0.001)
        elapsed = time.perf_counter() - start
        assert done
        return done[0], elapsed, np.diff([start] + stamps).max()

    return watch
