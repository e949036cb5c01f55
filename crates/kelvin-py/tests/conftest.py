"""Fixtures: the repository root and the `kelvin` program the package is compared with."""

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
DATA = Path(__file__).resolve().parent / "data"


def _find_cli() -> Path:
    env = os.environ.get("KELVIN_BIN")
    if env:
        return Path(env)
    for t in ("target", "target-py"):
        p = REPO / t / "release" / "kelvin"
        if p.is_file():
            return p
    raise RuntimeError("no kelvin binary: build it (cargo build --release -p kelvin-cli) or set KELVIN_BIN")


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture(scope="session")
def data() -> Path:
    return DATA


@pytest.fixture(scope="session")
def cli():
    """Runs the kelvin program; returns the CompletedProcess (text)."""
    exe = _find_cli()

    def run(*args, cwd=None, check=True):
        r = subprocess.run([str(exe), *map(str, args)], cwd=cwd, capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"kelvin {' '.join(map(str, args))} failed ({r.returncode}): {r.stderr}")
        return r

    return run
