"""scripts/table_spikes.py, the paper's Figure 10 again (issue 30): on two real short table
runs, its counts against the runs' own transitions, and its refusals."""

import json
import shutil
import subprocess
from collections import Counter

import pytest

import curious
from conftest import one_line_error

ARMS = ("left_arm", "right_arm")
N = 40


@pytest.fixture(scope="module")
def runs(tmp_path_factory, curious_bin):
    root = tmp_path_factory.mktemp("spikes")
    out = []
    for seed, explorer in ((1, "curious"), (2, "curious"), (1, "random")):
        run = root / f"{explorer}-{seed}"
        subprocess.run([curious_bin, "explore", "--experiment", "table", "--transitions",
                        str(N), "--seed", str(seed), "--explorer", explorer, "--out", str(run),
                        "--no-progress"], check=True, capture_output=True)
        out.append(run)
    return out


def expected(run_dir, agent):
    """The agent's tries, near-table and blocked counts per (state, action), counted here."""
    run = curious.load_run(str(run_dir))
    mine = run.transitions["agent"] == agent
    tries, near, blocked = Counter(), Counter(), Counter()
    for t, e in zip(run.transitions[mine], [e for e, m in zip(run.events, mine) if m]):
        key = (int(t["state"]), int(t["action"]))
        tries[key] += 1
        near[key] += bool(e.get("near_table"))
        blocked[key] += t["ending"] == "blocked"
    return tries, near, blocked


def test_the_spikes_are_the_most_tried_and_described_by_their_tries(runs, tmp_path, script):
    out = tmp_path / "spikes.json"
    figure = tmp_path / "spikes.png"
    done = script("table_spikes.py", *runs, "--json", out, "--figure", figure,
                  "--figure-run", runs[1], "--top", 5)
    assert done.returncode == 0, done.stderr
    result = json.loads(out.read_text())
    assert set(result["conditions"]) == {"all curious", "all random"}
    assert result["conditions"]["all curious"]["seeds"] == [1, 2]
    for r in result["runs"]:
        for agent, a in r["agents"].items():
            assert sum(a["tries"]) == N
            tries, near, blocked = expected(r["run"], agent)
            top = max(tries.values())
            spikes = a["spikes"]
            assert spikes[0]["tries"] == top
            assert [s["tries"] for s in spikes] == sorted((s["tries"] for s in spikes),
                                                         reverse=True)
            for s in spikes:
                key = (s["state"], s["action"])
                assert s["tries"] == tries[key]
                assert s["blocked_share"] == pytest.approx(blocked[key] / tries[key])
                if agent in ARMS:
                    assert s["near_share"] == pytest.approx(near[key] / tries[key])
                else:
                    assert s["near_share"] is None  # the torso counts no near_table
        for arm in ARMS:
            f = r["agents"][arm]["figures"]
            tries, near, _ = expected(r["run"], arm)
            touching = [k for k in tries if near[k] / tries[k] >= 0.5]
            assert f["tried"] == len(tries)
            assert f["touching"] == len(touching)
            assert f["all_touching_share"] == pytest.approx(len(touching) / len(tries))
            assert 0 <= f["top_touching_share"] <= 1
    # The arms' likeness is read from the two arms' tries, state-action by state-action.
    r = result["runs"][0]
    assert r["arms_pearson"] == pytest.approx(curious.stats.pearson(
        r["agents"]["left_arm"]["tries"], r["agents"]["right_arm"]["tries"]))
    assert "| all curious | left_arm | 2 |" in done.stdout
    assert figure.stat().st_size > 10_000


def test_bad_input_is_one_line(runs, tmp_path, script):
    unfinished = tmp_path / "unfinished"
    shutil.copytree(runs[0], unfinished)
    summary = json.loads((unfinished / "summary.json").read_text())
    summary["interrupted"] = True
    (unfinished / "summary.json").write_text(json.dumps(summary))
    twin = tmp_path / "twin"
    shutil.copytree(runs[0], twin)
    for args, says in (([unfinished], "did not finish"),
                       ([runs[0], twin], "are both seed 1 of 'all curious'"),
                       ([tmp_path / "nowhere"], "not a directory"),
                       ([runs[0], "--top", 0], "--top: 0"),
                       ([runs[0], "--touching", 1.5], "--touching: 1.5"),
                       ([runs[0], "--top", "many"], "invalid int value"),
                       ([runs[0], "--figure", tmp_path / "f.png", "--figure-run", runs[1]],
                        "is not one of the runs given")):
        line = one_line_error(script("table_spikes.py", *args), "table_spikes")
        assert says in line, line


def test_a_run_without_two_arms_is_refused(tiny_run, script):
    line = one_line_error(script("table_spikes.py", tiny_run), "table_spikes")
    assert "not a table run" in line, line
