"""scripts/plot_success_distance.py and scripts/planner_tests.py on a small planners.json
made here: the numbers each computes (per model, pooled, per distance and planner), the
figure, and one line with exit 2 on bad input."""

import json

from conftest import one_line_error

PNG = b"\x89PNG\r\n\x1a\n"


def trial(pair, start, goal, distance, reached):
    return {"pair": pair, "start": start, "goal": goal, "distance": distance,
            "reached": reached, "reached_within_tolerance": reached}


# (pair, start, goal, distance) of each model's four trials, and who reached.
PAIRS = [[(0, 1, 2, 3), (1, 3, 4, 3), (2, 5, 6, 4), (3, 7, 8, 5)],
         [(0, 2, 1, 3), (1, 4, 3, 4), (2, 6, 5, 4), (3, 8, 7, None)]]
REACHED = {
    "direct": [[False, False, True, False], [True, False, False, False]],
    "graph": [[True, True, True, False], [True, True, False, True]],
    "rrt-connect": [[True, False, True, True], [False, True, True, False]],
}


def planners_json(tmp_path, name="planners.json", scene="shelf", planners=REACHED):
    models = []
    for m, pairs in enumerate(PAIRS):
        runs = [{"planner": p, "scenario": "static", "scene": scene,
                 "runs": [trial(*pair, reached[m][i]) for i, pair in enumerate(pairs)]}
                for p, reached in planners.items()]
        models.append({"run_dir": f"runs/{scene}-seed{m + 1}", "runs": runs})
    path = tmp_path / name
    path.write_text(json.dumps({"models": models}))
    return path


def test_success_against_distance_has_every_planners_numbers(script, tmp_path):
    source = planners_json(tmp_path)
    out, numbers = tmp_path / "success.png", tmp_path / "success.json"
    done = script("plot_success_distance.py", out, source, "--json", numbers)
    assert done.returncode == 0, done.stderr
    assert out.read_bytes()[:8] == PNG
    drawn = json.loads(numbers.read_text())
    [panel] = drawn["panels"]
    assert (panel["scene"], panel["scenario"]) == ("shelf", "static")
    by_planner = {p["planner"]: p for p in panel["planners"]}
    assert list(by_planner) == ["direct", "graph", "rrt-connect"]
    pooled = {p: [(b["distance"], b["successes"], b["trials"]) for b in by_planner[p]["pooled"]]
              for p in by_planner}
    # Distances 3 (three trials), 4 (three), 5 (one); the trial with no path is left out.
    assert pooled["direct"] == [(3, 1, 3), (4, 1, 3), (5, 0, 1)]
    assert pooled["graph"] == [(3, 3, 3), (4, 2, 3), (5, 0, 1)]
    assert pooled["rrt-connect"] == [(3, 1, 3), (4, 3, 3), (5, 1, 1)]
    models = [[(b["distance"], b["successes"], b["trials"]) for b in m]
              for m in by_planner["graph"]["models"]]
    assert models == [[(3, 2, 2), (4, 1, 1), (5, 0, 1)], [(3, 1, 1), (4, 1, 2)]]
    third = by_planner["direct"]["pooled"][0]
    assert abs(third["share"] - 1 / 3) < 1e-12
    assert 0.0 < third["low"] < 1 / 3 < third["high"] < 1.0


def test_success_against_distance_panels_per_scene_and_bad_input(script, tmp_path):
    shelf = planners_json(tmp_path, "shelf.json", "shelf")
    panel = planners_json(tmp_path, "panel.json", "panel", {"direct": REACHED["direct"]})
    numbers = tmp_path / "n.json"
    done = script("plot_success_distance.py", tmp_path / "s.png", shelf, panel, "--json", numbers)
    assert done.returncode == 0, done.stderr
    drawn = json.loads(numbers.read_text())["panels"]
    assert [(p["scene"], [q["planner"] for q in p["planners"]]) for p in drawn] == [
        ("shelf", ["direct", "graph", "rrt-connect"]), ("panel", ["direct"])]
    line = one_line_error(script("plot_success_distance.py", tmp_path / "x.png", shelf, shelf),
                          "plot_success_distance")
    assert "in another file too" in line
    line = one_line_error(script("plot_success_distance.py", tmp_path / "x.png",
                                 tmp_path / "none.json"), "plot_success_distance")
    assert "none.json: cannot read" in line
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"runs": []}))
    line = one_line_error(script("plot_success_distance.py", tmp_path / "x.png", bad),
                          "plot_success_distance")
    assert 'no "models" list' in line
    one_line_error(script("plot_success_distance.py", tmp_path / "x.png", shelf, "--measure",
                          "speed"), "plot_success_distance")
    assert not (tmp_path / "x.png").exists()


def test_planner_tests_compare_each_planner_with_the_direct_move(script, tmp_path):
    source = planners_json(tmp_path)
    numbers = tmp_path / "tests.json"
    done = script("planner_tests.py", source, "--json", numbers)
    assert done.returncode == 0, done.stderr
    tests = {t["planner"]: t for t in json.loads(numbers.read_text())["tests"]}
    assert list(tests) == ["graph", "rrt-connect"]
    graph = tests["graph"]
    assert graph["versus"] == "direct"
    # Model 0: graph alone 2, direct alone 0, both 1, neither 1; model 1: graph alone 2,
    # direct alone 0, both 1, neither 1 (no path counts: the pair ran).
    assert [(m["only_planner"], m["only_direct"], m["both"], m["neither"])
            for m in graph["per_model"]] == [(2, 0, 1, 1), (2, 0, 1, 1)]
    assert graph["per_model"][0]["p_value"] == 0.5
    # Pooled: 4 against 0 of 8 pairs, 2 / 2^4.
    assert (graph["pooled"]["pairs"], graph["pooled"]["only_planner"],
            graph["pooled"]["only_direct"]) == (8, 4, 0)
    assert graph["pooled"]["p_value"] == 0.125
    rrt = tests["rrt-connect"]["pooled"]
    assert (rrt["only_planner"], rrt["only_direct"], rrt["both"], rrt["neither"]) == (4, 1, 1, 2)
    assert abs(rrt["p_value"] - 2 * 6 / 32) < 1e-12
    assert "| shelf | static | graph | 2 / 0 (0.500); 2 / 0 (0.500) | 8 | 4 / 0 | 0.1250 |" \
        in done.stdout
    line = one_line_error(script("planner_tests.py", planners_json(
        tmp_path, "alone.json", planners={"graph": REACHED["graph"]})), "planner_tests")
    assert "no planner beside the direct move" in line


def test_both_scripts_refuse_a_bad_planners_json_alike(script, tmp_path):
    # One reader: the same bad file gives the two scripts the same line after their names.
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"models": [{"run_dir": "m", "runs": [
        {"planner": "direct", "scenario": "static", "runs": [{"pair": 0}]}]}]}))
    plot = one_line_error(script("plot_success_distance.py", tmp_path / "x.png", bad),
                          "plot_success_distance")
    tests = one_line_error(script("planner_tests.py", bad), "planner_tests")
    assert plot.split(": ", 1)[1] == tests.split(": ", 1)[1]
    assert f'{bad}: models[0].runs[0].runs[0]: no "start"' in tests
    assert not (tmp_path / "x.png").exists()
