"""Shared set-up of the harmex Python tests: where the module, the CLI and the data are.

ctest runs them with PYTHONPATH at build/python, HARMEX_CLI the `harmex` binary and
HARMEX_SOURCE_DIR the repository (tests/CMakeLists.txt)."""

import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("HARMEX_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
TINY_ROOM = str(SOURCE_DIR / "tests" / "data" / "tiny_room.yaml")


@pytest.fixture(scope="session")
def cli():
    """Runs the `harmex` CLI with arguments; returns the completed process."""
    binary = os.environ.get("HARMEX_CLI")
    if not binary:
        pytest.fail("HARMEX_CLI is not set: run these tests through ctest, or set it to "
                    "build/bin/harmex")

    def run(*args):
        r = subprocess.run([binary, *map(str, args)], capture_output=True, text=True)
        assert r.returncode == 0, f"harmex {' '.join(map(str, args))}: {r.stdout}{r.stderr}"
        return r
    return run


@pytest.fixture(scope="session")
def tiny_room():
    return TINY_ROOM
