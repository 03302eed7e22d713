"""Shared fixtures of the scripts' tests: the program, the source tree, and how to run a
script the way a user does (Debian's /usr/bin/python3, or bash)."""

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
def build_dir():
    return _path("CURIOUS_BUILD_DIR")


@pytest.fixture(scope="session")
def source_dir():
    return _path("CURIOUS_SOURCE_DIR")


@pytest.fixture(scope="session")
def script(source_dir):
    """script(NAME, *ARGS, cwd=None): runs scripts/NAME (by its interpreter: bash for .sh,
    /usr/bin/python3 for .py) and returns the finished process, output as text."""

    def run(name, *args, cwd=None, env=None):
        path = os.path.join(source_dir, "scripts", name)
        interpreter = "bash" if name.endswith(".sh") else "/usr/bin/python3"
        return subprocess.run([interpreter, path, *map(str, args)], capture_output=True,
                              text=True, cwd=cwd, env=env, timeout=240)

    return run


def one_line_error(done, prog):
    """The process failed with exit 2 and one stderr line `PROG: ...`, nothing on stdout."""
    assert done.returncode == 2, (done.returncode, done.stdout, done.stderr)
    lines = done.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{prog}: "), done.stderr
    assert done.stdout == "", done.stdout
    return lines[0]


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory, curious_bin):
    """A 30-transition single-arm run made by the command line."""
    out = tmp_path_factory.mktemp("tiny") / "run"
    subprocess.run([curious_bin, "explore", "--experiment", "single-arm", "--set",
                    "transitions=30", "--out", str(out), "--no-progress"],
                   check=True, capture_output=True)
    return out
