"""Shared by the tests: the repository, and the `tvsmc` CLI the package is compared against.

The CLI is `$TVSMC_BIN` if set, else the repository's `target/debug/tvsmc` (CI builds it with
`cargo test --workspace` before pytest runs), built with `cargo build --bin tvsmc` if missing.
"""

import os
import subprocess
from pathlib import Path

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
