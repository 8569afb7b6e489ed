"""Shared fixtures of the Python module's tests: the program, a scratch folder, the shipped case."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SHIPPED_CASE = ROOT / "datasets" / "brussels_t2000" / "case.toml"


@pytest.fixture(scope="session")
def program():
    """Runs the railvib program (RAILVIB_EXE, set by ctest): (exit code, stdout, stderr)."""
    exe = os.environ.get("RAILVIB_EXE")
    if not exe:
        pytest.skip("RAILVIB_EXE is not set (ctest sets it)")

    def run(*args, cwd=None):
        r = subprocess.run([exe, *map(str, args)], cwd=cwd, capture_output=True, text=True)
        return r.returncode, r.stdout, r.stderr

    return run
