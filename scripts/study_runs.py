"""The run directories a statistics script was given, for the scripts beside this file.

A study's `stats:` entry passes its runs one argument each (`{run_dirs}`,
docs/study-format.md); by hand it is shorter to name the study directory. So each path is
either a run directory (it holds summary.json) or a study directory (it holds runs/, as
`curious study --out DIR` makes it), which stands for every run in DIR/runs/, in name
order. What identifies a run (its experiment, seed, k, lattice) is read from the run's own
files, never from its name.

Errors: ValueError with one line naming the path.
"""

import os

import yaml


def run_dirs(paths):
    """The run directories of PATHS (run or study directories), in the order given."""
    if not paths:
        raise ValueError("no run or study directory given")
    found = []
    for path in paths:
        if os.path.isfile(os.path.join(path, "summary.json")):
            found.append(path)
        elif os.path.isdir(os.path.join(path, "runs")):
            runs = os.path.join(path, "runs")
            found.extend(os.path.join(runs, name) for name in sorted(os.listdir(runs))
                         if os.path.isdir(os.path.join(runs, name)))
        elif os.path.isdir(path):
            raise ValueError(f"{path}: neither a run (no summary.json) nor a study directory "
                             "(no runs/)")
        else:
            raise ValueError(f"{path}: no such directory")
    if not found:
        raise ValueError(f"{' '.join(paths)}: no runs")
    return found


def read_spec(run_dir):
    """RUN_DIR/spec.yaml (every default filled in, docs/run-format.md) as a dict."""
    path = os.path.join(run_dir, "spec.yaml")
    try:
        with open(path, encoding="utf-8") as f:
            spec = yaml.safe_load(f)
    except FileNotFoundError:
        raise ValueError(f"{path}: missing") from None
    except (OSError, yaml.YAMLError) as e:
        raise ValueError(f"{path}: not readable YAML ({str(e).splitlines()[0]})") from None
    if not isinstance(spec, dict):
        raise ValueError(f"{path}: expected a mapping at the top level")
    return spec
