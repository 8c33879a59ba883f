"""Fixtures of the Python module's tests (run by ctest as python_pytest:
PYTHONPATH=BUILD/python /usr/bin/python3 -m pytest python/tests)."""
import os
import pathlib
import shutil

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("SNAKESIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
DEMO = SOURCE_DIR / "experiments" / "demo_serpentine_002.yaml"


def _binary():
    env = os.environ.get("SNAKESIM_BINARY")
    if env:
        return env
    for c in (SOURCE_DIR / "build" / "snakesim",):
        if c.is_file():
            return str(c)
    return shutil.which("snakesim")


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


@pytest.fixture(scope="session")
def demo_path():
    return DEMO


@pytest.fixture(scope="session")
def cli():
    exe = _binary()
    if exe is None:
        pytest.fail("the snakesim program was not found (set SNAKESIM_BINARY)")
    return exe
