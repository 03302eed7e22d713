"""scripts/curious_import.py: how the statistics scripts find the built package."""

import os
import shutil
import subprocess
import sys

import curious

SCRIPT = os.path.join(os.environ["CURIOUS_SOURCE_DIR"], "scripts", "curious_import.py")
PROBE = ("import sys; sys.path.insert(0, sys.argv[1]); from curious_import import import_curious; "
         "c = import_curious('probe'); print(c.__file__); print(hasattr(c, 'stats'))")


def _run(scripts_dir, env):
    return subprocess.run([sys.executable, "-c", PROBE, str(scripts_dir)], env=env,
                          capture_output=True, text=True)


def _without_pythonpath():
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)
    return env


def test_pythonpath_gives_the_package_with_its_statistics():
    result = _run(os.path.dirname(SCRIPT), dict(os.environ))
    assert result.returncode == 0, result.stderr
    path, has_stats = result.stdout.split()
    assert os.path.samefile(path, curious.__file__) and has_stats == "True"


def test_without_pythonpath_the_source_trees_build_is_found(tmp_path):
    scripts = tmp_path / "scripts"
    scripts.mkdir()
    shutil.copy(SCRIPT, scripts)
    (tmp_path / "build").mkdir()
    # The built package's folder, where `make build` puts it beside scripts/.
    os.symlink(os.path.dirname(os.path.dirname(curious.__file__)), tmp_path / "build" / "python")
    result = _run(scripts, _without_pythonpath())
    assert result.returncode == 0, result.stderr
    assert result.stdout.split()[1] == "True"


def test_not_built_is_one_line_and_exit_2(tmp_path):
    scripts = tmp_path / "scripts"
    scripts.mkdir()
    shutil.copy(SCRIPT, scripts)
    result = _run(scripts, _without_pythonpath())
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("probe: the Python package curious is not built")
