"""Python's errors name its own keyword arguments (or the spec keys `set` takes), never a
command-line flag: one representative bad argument per entry point."""

import numpy as np
import pytest

import curious


def _explore(tmp_path, **kwargs):
    args = {"experiment": "single-arm", "transitions": 2, "out": str(tmp_path / "run")} | kwargs
    return curious.explore(**args)


def _file_in_the_way(tmp_path):
    (tmp_path / "afile").write_text("not a directory")
    return str(tmp_path / "afile" / "run")


CASES = [
    # (entry point, keyword the message must name, call)
    ("explore", "experiment", lambda p: _explore(p, experiment="maze")),
    ("explore", "explorer", lambda p: _explore(p, explorer="greedy")),
    ("explore", "transitions", lambda p: _explore(p, transitions=0)),
    ("explore", "transitions", lambda p: _explore(p, transitions=99999999999)),
    ("explore", "seed", lambda p: _explore(p, seed=-1)),
    ("explore", "out", lambda p: _explore(p, out=None)),
    ("explore", "overwrite", lambda p: (_explore(p), _explore(p))),
    ("explore", "out", lambda p: _explore(p, out=_file_in_the_way(p))),
    ("explore", "robots_dir", lambda p: _explore(p, robots_dir=str(p / "none"))),
    ("explore", "imperfection", lambda p: _explore(p, imperfection=11)),
    ("Env", "seed", lambda p: curious.Env(seed=-1)),
    ("Env", "max_transitions", lambda p: curious.Env(max_transitions=0)),
    ("Env", "experiment", lambda p: curious.Env("maze")),
    ("MultiAgentEnv", "seed", lambda p: curious.MultiAgentEnv("table", seed="1")),
    ("load_run", "path", lambda p: curious.load_run(str(p / "none"))),
    ("StateSpace.lattice", "dims", lambda p: curious.StateSpace.lattice(dims=0)),
    ("StateSpace.lattice", "k", lambda p: curious.StateSpace.lattice(dims=2, k=0)),
    ("StateSpace.from_samples", "samples",
     lambda p: curious.StateSpace.from_samples(np.zeros(3))),
    ("StateSpace.from_file", "sample file",
     lambda p: curious.StateSpace.from_file(str(p / "none"))),
]


@pytest.mark.parametrize("entry, keyword, call", CASES,
                         ids=[f"{entry}-{keyword}-{i}" for i, (entry, keyword, _) in
                              enumerate(CASES)])
def test_a_bad_argument_is_named_in_pythons_terms(tmp_path, entry, keyword, call):
    with pytest.raises((ValueError, TypeError, FileNotFoundError, curious.Error)) as info:
        call(tmp_path)
    message = str(info.value)
    assert keyword in message, f"{entry}: '{message}' does not name {keyword}"
    assert "--" not in message, f"{entry}: '{message}' names a command-line flag"
    assert "\n" not in message


def test_a_number_out_of_range_says_the_spec_keys_range(tmp_path):
    with pytest.raises(ValueError, match=r"^transitions: 99999999999 is out of range "
                                         r"\(1 to 10\^9\)$"):
        _explore(tmp_path, transitions=99999999999)
    assert not (tmp_path / "run").exists()


def test_missing_parents_of_out_are_made(tmp_path):
    out = tmp_path / "made" / "for" / "run"
    summary = _explore(tmp_path, out=str(out))
    assert summary["transitions"] == 2
    assert (out / "summary.json").exists()
