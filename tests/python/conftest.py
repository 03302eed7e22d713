"""Shared fixtures of the Python API's tests: the programs under test and small runs."""

import os
import subprocess

import pytest


def _path(variable):
    value = os.environ.get(variable)
    if not value:
        pytest.exit(f"{variable} is not set: run these tests through ctest (make test)", 2)
    return value


@pytest.fixture(scope="session")
def curious_bin():
    return _path("CURIOUS_BIN")


@pytest.fixture(scope="session")
def reference_run_bin():
    return _path("CURIOUS_REFERENCE_RUN")


@pytest.fixture(scope="session")
def cli_run(tmp_path_factory, curious_bin):
    """A 20-transition single-arm run made by the command line."""
    out = tmp_path_factory.mktemp("cli") / "run"
    subprocess.run([curious_bin, "explore", "--experiment", "single-arm", "--transitions", "20",
                    "--seed", "3", "--out", str(out), "--no-progress"],
                   check=True, capture_output=True)
    return out
