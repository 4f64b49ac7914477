"""Fixtures: the repository's domain and problems, and the `c3c` binary when it is built."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

import c3c

ROOT = Path(__file__).resolve().parents[2]


def c3c_binary():
    """The CLI to compare against: $C3C_BIN, else target/debug/c3c, else `c3c` on PATH."""
    env = os.environ.get("C3C_BIN")
    if env:
        return env
    built = ROOT / "target" / "debug" / "c3c"
    if built.exists():
        return str(built)
    return shutil.which("c3c")


@pytest.fixture(scope="session")
def cli():
    exe = c3c_binary()
    if exe is None:
        pytest.skip("the c3c binary is not built (cargo build)")
    return exe


@pytest.fixture(scope="session")
def domain():
    return c3c.Domain.from_file(ROOT / "domains" / "minitaur.c3")


def problem(name):
    return c3c.Problem.from_file(ROOT / "problems" / f"{name}.c3")


def cli_plan(exe, name, contracts="global", seed=0):
    out = subprocess.run(
        [exe, "plan", str(ROOT / "domains" / "minitaur.c3"), str(ROOT / "problems" / f"{name}.c3"),
         "--format", "json", "--contracts", contracts, "--seed", str(seed)],
        capture_output=True, text=True, check=False,
    )
    return out.stdout
