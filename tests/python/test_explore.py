"""curious.explore with built-in and Python explorers: the same run directory as the CLI."""

import csv
import json
import os
import random
import shutil
import signal
import sqlite3
import subprocess
import sys

import pytest

import curious


class LowestLeastTried:
    """Least-tried, ties to the lowest action index: python_reference_run's rule."""

    def choose(self, state, model):
        tries = [model.tries(state, a) for a in range(model.space.num_actions(state))]
        return tries.index(min(tries))


def transitions(run, file="transitions.csv"):
    with open(os.path.join(run, file)) as f:
        return [{k: v for k, v in row.items() if k != "reward"} | {"reward": float(row["reward"])}
                for row in csv.DictReader(f)]


def test_a_python_explorer_gives_the_cpp_explorers_transitions(tmp_path, reference_run_bin):
    cpp = tmp_path / "cpp"
    subprocess.run([reference_run_bin, "single-arm", str(cpp), "40", "5"], check=True)
    summary = curious.explore("single-arm", explorer=LowestLeastTried(), transitions=40, seed=5,
                              out=str(tmp_path / "py"))
    assert summary["explorer"] == "LowestLeastTried"
    assert summary["transitions"] == 40
    assert transitions(tmp_path / "py") == transitions(cpp)
    with open(tmp_path / "py" / "model.json") as a, open(cpp / "model.json") as b:
        assert a.read().replace("LowestLeastTried", "lowest-least-tried") == b.read()


def test_built_in_explorer_by_name(tmp_path, curious_bin):
    out = tmp_path / "run"
    summary = curious.explore("single-arm", explorer="random", transitions=10, seed=2, out=str(out))
    assert summary["explorer"] == "random"
    cli = tmp_path / "cli"
    subprocess.run([curious_bin, "explore", "--experiment", "single-arm", "--explorer", "random",
                    "--transitions", "10", "--seed", "2", "--out", str(cli), "--no-progress"],
                   check=True, capture_output=True)
    assert transitions(out) == transitions(cli)
    # The CLI's report and status read it like its own.
    status = subprocess.run([curious_bin, "status", str(out)], capture_output=True, text=True)
    assert status.returncode == 0 and "complete" in status.stdout


class SeededRandom:
    """A random explorer whose generator is saved in checkpoints; it can fail on purpose."""

    name = "seeded-random"

    def __init__(self, seed, fail_at=None):
        self.rng = random.Random(seed)
        self.fail_at = fail_at
        self.observed = 0

    def choose(self, state, model):
        if self.fail_at is not None and self.observed == self.fail_at:
            raise RuntimeError("stopped on purpose")
        return self.rng.randrange(model.space.num_actions(state))

    def observe(self, state, action, next_state):
        self.observed += 1

    def get_state(self):
        return repr(self.rng.getstate()).encode()

    def set_state(self, state):
        self.rng.setstate(eval(state.decode()))  # our own repr of a tuple of ints


def test_a_stopped_python_run_resumes_as_if_never_stopped(tmp_path, curious_bin):
    whole = tmp_path / "whole"
    curious.explore("single-arm", explorer=SeededRandom(4), transitions=24, seed=3, out=str(whole))
    broken = tmp_path / "broken"
    with pytest.raises(RuntimeError, match="on purpose"):
        curious.explore("single-arm", explorer=SeededRandom(4, fail_at=11), transitions=24, seed=3,
                        out=str(broken))
    assert not (broken / "summary.json").exists()
    # A fresh object: its generator comes back from the checkpoint, not from its seed.
    with pytest.raises(ValueError, match="made by explorer 'seeded-random'"):
        curious.explore(out=str(broken), resume=True)
    with pytest.raises(ValueError, match="resume: explorer.kind contradicts"):
        curious.explore(explorer="random", out=str(broken), resume=True)
    with pytest.raises(ValueError, match="resume: explorer.name contradicts"):
        curious.explore(explorer=LowestLeastTried(), out=str(broken), resume=True)
    with pytest.raises(ValueError, match="resume: seed contradicts"):
        curious.explore(explorer=SeededRandom(4), out=str(broken), resume=True, seed=9)
    summary = curious.explore(explorer=SeededRandom(999), out=str(broken), resume=True)
    assert summary["transitions"] == 24
    assert transitions(broken) == transitions(whole)
    # The CLI refuses to continue what only Python can.
    cli = subprocess.run([curious_bin, "explore", "--resume", str(broken), "--transitions", "30"],
                         capture_output=True, text=True)
    assert cli.returncode != 0 and "curious.explore" in cli.stderr
    assert len(cli.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("flags, kwargs", [
    (["--seed", "9"], {"seed": 9}),
    (["--explorer", "random"], {"explorer": "random"}),
    (["--set", "reactive.damping=30"], {"set": {"reactive.damping": 30}}),
    (["--imperfection", "0"], {"imperfection": 0}),
    (["--transitions", "10"], {"transitions": 10}),
])
def test_the_cli_and_python_refuse_a_contradicting_resume_alike(cli_run, curious_bin, flags,
                                                                 kwargs):
    before = (cli_run / "run.sqlite").read_bytes()
    cli = subprocess.run([curious_bin, "explore", "--resume", str(cli_run), "--no-progress",
                          *flags], capture_output=True, text=True)
    with pytest.raises(ValueError) as python:
        curious.explore(out=str(cli_run), resume=True, **kwargs)
    assert cli.returncode == 1
    assert cli.stderr == f"curious: {python.value}\n"
    assert str(python.value).startswith("resume: ")
    assert "--" not in str(python.value)
    assert (cli_run / "run.sqlite").read_bytes() == before


def test_a_resume_names_the_first_key_its_arguments_change(cli_run):
    with pytest.raises(ValueError) as info:
        curious.explore(out=str(cli_run), resume=True, seed=9, set={"reactive.damping": 30})
    assert str(info.value) == (f"resume: seed contradicts the run in '{cli_run}' (its settings "
                               "are in its spec.yaml); only transitions may change")
    # What the run already is, said again, changes nothing: the complete run is not rerun.
    same = curious.explore(out=str(cli_run), resume=True, seed=3, explorer="curious",
                           transitions=20)
    assert same["transitions"] == 20


def test_a_resume_onto_changed_dynamics_is_refused_unless_allowed(tmp_path, curious_bin):
    robots = tmp_path / "robots"
    shutil.copytree(os.path.join(os.environ["CURIOUS_SOURCE_DIR"], "robots"), robots)
    out = tmp_path / "run"
    curious.explore("single-arm", transitions=10, seed=2, out=str(out), robots_dir=str(robots))
    description = robots / "icub" / "robot.yaml"
    text = description.read_text()
    changed = text.replace("{joints: [r_elbow, l_elbow], kp: 120,",
                           "{joints: [r_elbow, l_elbow], kp: 121,")
    assert changed != text
    description.write_text(changed)
    before = (out / "run.sqlite").read_bytes()
    with pytest.raises(ValueError) as refused:
        curious.explore(out=str(out), resume=True, transitions=15, robots_dir=str(robots))
    assert str(refused.value) == (
        f"resume: the robot description changed since the run began ({description.resolve()}); "
        "allow_changed_dynamics=True to resume anyway")
    assert (out / "run.sqlite").read_bytes() == before
    # The CLI refuses it alike, in its own terms.
    cli = subprocess.run([curious_bin, "--robots", str(robots), "explore", "--resume", str(out),
                          "--transitions", "15", "--no-progress"], capture_output=True, text=True)
    assert cli.returncode == 1
    assert cli.stderr == (f"curious: {str(refused.value).split('; ')[0]}; "
                          "--allow-changed-dynamics to resume anyway\n")
    with pytest.warns(UserWarning, match="resumed anyway"):
        summary = curious.explore(out=str(out), resume=True, transitions=15,
                                  robots_dir=str(robots), allow_changed_dynamics=True)
    assert summary["transitions"] == 15
    con = sqlite3.connect(f"file:{out / 'run.sqlite'}?mode=ro", uri=True)
    (changes,), = con.execute("SELECT value FROM meta WHERE key = 'dynamics.changes'")
    assert "the robot description changed" in changes and '"after_transitions":10' in changes


class SignalsItself(LowestLeastTried):
    """Sends its own process `signum` at its `at`-th choice, as a Ctrl-C would come."""

    def __init__(self, signum, at):
        self.signum, self.at, self.calls = signum, at, 0

    def choose(self, state, model):
        self.calls += 1
        if self.calls == self.at:
            os.kill(os.getpid(), self.signum)
        return super().choose(state, model)


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_stops_the_run_written_and_resumable(tmp_path, signum):
    whole = tmp_path / "whole"
    curious.explore("single-arm", explorer=LowestLeastTried(), transitions=12, seed=2,
                    out=str(whole))
    out = tmp_path / "run"
    with pytest.raises(KeyboardInterrupt):
        curious.explore("single-arm", explorer=SignalsItself(signum, 4), transitions=12, seed=2,
                        out=str(out))
    assert (out / "run.sqlite").exists()
    # Python's own handlers are back once the run is over.
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL
    summary = curious.explore(explorer=SignalsItself(signum, 0), out=str(out), resume=True)
    assert summary["transitions"] == 12
    assert transitions(out) == transitions(whole)


class Returns:
    def __init__(self, value):
        self.value = value

    def choose(self, state, model):
        return self.value


@pytest.mark.parametrize("value, error, text", [
    (99, ValueError, "out of range"), (-1, ValueError, "out of range"),
    ("0", ValueError, "not an action index"), (None, ValueError, "not an action index"),
    (0.0, ValueError, "not an action index"),
])
def test_an_explorers_bad_choice_raises_and_leaves_a_resumable_run(tmp_path, value, error, text):
    out = tmp_path / "run"
    with pytest.raises(error, match=text) as info:
        curious.explore("single-arm", explorer=Returns(value), transitions=5, out=str(out))
    assert "\n" not in str(info.value)
    assert (out / "run.sqlite").exists() and not (out / "summary.json").exists()


class Keeps:
    def choose(self, state, model):
        self.model = model
        return 0


def test_a_model_kept_after_the_run_raises_instead_of_crashing(tmp_path):
    keeper = Keeps()
    curious.explore("single-arm", explorer=keeper, transitions=2, out=str(tmp_path / "run"))
    with pytest.raises(curious.Error, match="ended"):
        keeper.model.tries(0, 0)


def test_the_model_given_to_choose_is_read_only(tmp_path):
    class Writes:
        def choose(self, state, model):
            model.observe(state, 0, state)
            return 0
    with pytest.raises(ValueError, match="read-only"):
        curious.explore("single-arm", explorer=Writes(), transitions=2, out=str(tmp_path / "r"))


@pytest.mark.parametrize("kwargs, error, text", [
    ({"explorer": object()}, TypeError, "choose"),
    ({"explorer": "greedy"}, ValueError, "greedy"),
    ({"transitions": 0}, ValueError, "transitions"),
    ({"transitions": "5"}, TypeError, "transitions"),
    ({"out": None}, ValueError, "out"),
    ({"experiment": "/nonexistent/x.yaml"}, FileNotFoundError, "x.yaml"),
    ({"resume": True, "experiment": None}, FileNotFoundError, "run database"),
    ({"transitions": 2**40}, ValueError, "out of range"),
])
def test_bad_explore_arguments_raise(tmp_path, kwargs, error, text):
    args = {"experiment": "single-arm", "transitions": 3, "out": str(tmp_path / "new")} | kwargs
    with pytest.raises(error, match=text):
        curious.explore(**args)


def test_an_existing_run_is_not_overwritten(tmp_path):
    out = tmp_path / "run"
    curious.explore("single-arm", explorer="random", transitions=2, out=str(out))
    before = (out / "transitions.csv").read_text()
    with pytest.raises(curious.Error):
        curious.explore("single-arm", explorer="random", transitions=3, out=str(out))
    assert (out / "transitions.csv").read_text() == before


def test_numpy_integers_are_actions(tmp_path):
    class Argmax:
        def choose(self, state, model):
            import numpy as np
            return np.argmax(-model.tries_array[state])  # an np.int64
    summary = curious.explore("single-arm", explorer=Argmax(), transitions=3, out=str(tmp_path / "r"))
    assert summary["transitions"] == 3


def test_a_complete_run_is_not_run_again(tmp_path):
    out = tmp_path / "run"
    first = curious.explore("single-arm", explorer="random", transitions=3, out=str(out))
    before = (out / "transitions.csv").stat().st_mtime_ns
    again = curious.explore(out=str(out), resume=True)
    assert again == first
    assert (out / "transitions.csv").stat().st_mtime_ns == before
    with pytest.raises(ValueError, match="drop experiment"):
        curious.explore("table", out=str(out), resume=True)


def test_an_external_spec_needs_its_object(tmp_path):
    out = tmp_path / "run"
    with pytest.raises(ValueError, match="give the object"):
        curious.explore(set={"explorer.kind": "external", "explorer.name": "zz"}, out=str(out))
    assert not out.exists()


def test_a_failing_get_state_is_refused_before_anything_is_written(tmp_path):
    class BadState(LowestLeastTried):
        def get_state(self):
            return "not bytes"
    out = tmp_path / "run"
    with pytest.raises(ValueError, match="bytes"):
        curious.explore(explorer=BadState(), transitions=3, out=str(out))
    assert not out.exists()


def test_built_in_count_bonus_is_the_python_examples_rule(tmp_path):
    """explorer="count-bonus" makes examples/python_explorer.py's CountBonus choices."""
    import importlib.util
    path = os.path.join(os.environ["CURIOUS_SOURCE_DIR"], "examples", "python_explorer.py")
    spec = importlib.util.spec_from_file_location("python_explorer", path)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    py, cpp = tmp_path / "py", tmp_path / "cpp"
    curious.explore("single-arm", explorer=example.CountBonus(), transitions=40, seed=3,
                    out=str(py))
    summary = curious.explore("single-arm", explorer="count-bonus", transitions=40, seed=3,
                              out=str(cpp))
    assert summary["explorer"] == "count-bonus"
    assert transitions(py) == transitions(cpp)
    with open(py / "model.json") as a, open(cpp / "model.json") as b:
        assert a.read() == b.read()


def test_an_agents_own_explorer_is_honoured_over_the_runs(tmp_path):
    own = {"agents.right_arm.explorer.kind": "random"}
    plain = curious.explore("single-arm", explorer="random", transitions=12, seed=2,
                            out=str(tmp_path / "plain"))
    mine = curious.explore("single-arm", transitions=12, seed=2, out=str(tmp_path / "own"),
                           set=own)
    assert mine["explorer"] == plain["explorer"] == "random"  # one agent: its explorer is the run's
    assert transitions(tmp_path / "own") == transitions(tmp_path / "plain")
    # A Python explorer is the run's default: the agent that names its own keeps it.
    python = curious.explore("single-arm", explorer=SeededRandom(1), transitions=12, seed=2,
                             out=str(tmp_path / "python"), set=own)
    assert transitions(tmp_path / "python") == transitions(tmp_path / "plain")
    assert python["explorer"] == "random"


def test_a_mixed_run_records_each_agents_explorer_and_resume_keeps_it(tmp_path, curious_bin):
    out = tmp_path / "mixed"
    summary = curious.explore("table", transitions=4, seed=3, out=str(out),
                              set={"agents.torso.explorer.kind": "random",
                                   "agents.left_arm.explorer.kind": "random"})
    assert summary["explorer"] == "curious"  # the run's default
    assert {name: a["explorer"] for name, a in summary["agents"].items()} == {
        "torso": "random", "left_arm": "random", "right_arm": "curious"}
    assert "explorer:\n      kind: random" in (out / "spec.yaml").read_text()
    for agent, explorer in (("torso", "random"), ("right_arm", "curious")):
        with open(out / f"model_{agent}.json") as f:
            assert json.load(f)["metadata"]["explorer"] == explorer
    # What names the run's explorer names each agent's.
    status = subprocess.run([curious_bin, "status", str(out)], capture_output=True, text=True)
    assert "mixed (torso random, left_arm random, right_arm curious)" in status.stdout
    interest = subprocess.run(
        [sys.executable, os.path.join(os.environ["CURIOUS_SOURCE_DIR"], "scripts", "interest.py"),
         "--json", str(tmp_path / "interest.json"), str(out)], capture_output=True, text=True)
    assert interest.returncode == 0, interest.stderr
    rows = json.loads((tmp_path / "interest.json").read_text())["runs"]
    assert {r["agent"]: r["explorer"] for r in rows} == {"left_arm": "random",
                                                         "right_arm": "curious"}
    # The constrained goals, as the reactive layer's margins say: the cable corner (states
    # 24-26, shoulder pitch 25 %, roll and yaw 75 %, docs/results.md), the torso's none.
    for arm, rule in (("left_arm", "l_cable_2_lower"), ("right_arm", "r_cable_2_lower")):
        rules = curious.broken_rules(str(out), arm)
        assert len(rules) == 81
        assert {s: r for s, r in enumerate(rules) if r} == {s: [rule] for s in (24, 25, 26)}
    assert not any(curious.broken_rules(str(out), "torso"))
    assert curious.broken_rules(str(out), "right_arm", samples=[[0.25, 0.75, 0.75, 0.5],
                                                                 [0.5, 0.5, 0.5, 0.5]]) == [
        ["r_cable_2_lower"], []]
    with pytest.raises(ValueError, match="has no agent 'head'"):
        curious.broken_rules(str(out), "head")
    with pytest.raises(ValueError, match="learns 4 joints"):
        curious.broken_rules(str(out), "right_arm", samples=[[0.5]])
    before = (out / "run.sqlite").read_bytes()
    # The key named is the deepest that tells the specs apart: the kind where both have one,
    # the agent's explorer where only the override gives one.
    for key, value, named in (("agents.torso.explorer.kind", "curious", "agents.torso.explorer.kind"),
                              ("agents.right_arm.explorer.kind", "random", "agents.right_arm.explorer")):
        with pytest.raises(ValueError, match=f"resume: {named} contradicts"):
            curious.explore(out=str(out), resume=True, transitions=6, set={key: value})
        cli = subprocess.run([curious_bin, "explore", "--resume", str(out), "--no-progress",
                              "--transitions", "6", "--set", f"{key}={value}"],
                             capture_output=True, text=True)
        assert cli.returncode == 1
        assert cli.stderr.startswith(f"curious: resume: {named} contradicts"), cli.stderr
        assert len(cli.stderr.strip().splitlines()) == 1
    assert (out / "run.sqlite").read_bytes() == before
    # The run's own setting, said again, is no contradiction.
    again = curious.explore(out=str(out), resume=True, transitions=5,
                            set={"agents.left_arm.explorer.kind": "random"})
    assert again["agents"]["torso"]["explorer"] == "random"
