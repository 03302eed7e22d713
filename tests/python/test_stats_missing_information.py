"""curious.stats' missing-information block (issue 29): reading a run's
missing-information.csv and its robot time, the level a curve reaches, the band over seeds
and the panel figure, on fabricated files with known numbers."""

import math

import numpy as np
import pytest

from curious import stats

HEADER = "transition,total,untried,deterministic,varying,own,own_infinite\n"


def write_run(root, name, rows, durations=None):
    """A run directory with a missing-information.csv of rows (transition, total, varying)
    and, given durations, a transitions.csv whose actions last that long."""
    path = root / name
    path.mkdir(parents=True)
    text = HEADER + "".join(f"{t},{total},0,{total - varying},{varying},0,0\n"
                            for t, total, varying in rows)
    (path / "missing-information.csv").write_text(text)
    if durations is not None:
        lines, start = [], 0.0
        for i, d in enumerate(durations):
            lines.append(f"{i},0,0,1,1,{start},{d},settled,0.5\n")
            start += d
        (path / "transitions.csv").write_text(
            "transition,state,action,goal,next_state,start_robot_s,duration_s,end,reward\n"
            + "".join(lines))
    return path


def test_reads_the_columns_as_arrays(tmp_path):
    run = write_run(tmp_path, "r", [(0, 100.0, 0.0), (10, 40.0, 5.0), (20, 8.0, 2.5)])
    mi = stats.read_missing_information(run)
    assert mi["transition"].tolist() == [0, 10, 20]
    assert mi["transition"].dtype.kind == "i"
    assert mi["total"].tolist() == [100.0, 40.0, 8.0]
    assert mi["varying"].tolist() == [0.0, 5.0, 2.5]
    assert mi["deterministic"].tolist() == [100.0, 35.0, 5.5]


@pytest.mark.parametrize("text, problem", [
    (None, "missing (the study's missing-information step)"),
    ("transition,total\n0,1\n", "no column 'untried' (header: transition,total)"),
    (HEADER, "no rows"),
    (HEADER + "0,x,0,0,0,0,0\n", "a row whose 'total' is not a number"),
    (HEADER + "0,inf,0,0,0,0,0\n", "a 'total' that is not finite"),
    (HEADER + "0,3,0,3,0,0,0\n0,2,0,2,0,0,0\n", "transitions must be whole numbers rising from 0"),
    (HEADER + "5,3,0,3,0,0,0\n", "transitions must be whole numbers rising from 0"),
])
def test_a_bad_file_is_one_line_naming_it(tmp_path, text, problem):
    run = tmp_path / "r"
    run.mkdir()
    if text is not None:
        (run / "missing-information.csv").write_text(text)
    with pytest.raises(stats.RunFileError) as e:
        stats.read_missing_information(run)
    assert str(e.value) == f"{run}/missing-information.csv: {problem}"


def test_robot_seconds_are_the_ends_of_the_transitions(tmp_path):
    run = write_run(tmp_path, "r", [(0, 1.0, 0.0)], durations=[2.0, 3.0, 5.0])
    assert stats.robot_seconds_at(run, [0, 1, 3]).tolist() == [0.0, 2.0, 10.0]
    with pytest.raises(stats.RunFileError) as e:
        stats.robot_seconds_at(run, [4])
    assert str(e.value) == f"{run}/transitions.csv: 3 transitions, fewer than 4"


def test_level_reached_is_the_first_point_at_or_below_the_share():
    x = np.array([0, 10, 20, 30])
    y = np.array([100.0, 60.0, 50.0, 9.0])
    assert stats.level_reached(x, y, 0.5) == 20.0   # exactly half counts
    assert stats.level_reached(x, y, 0.1) == 30.0
    assert stats.level_reached(x, y, 0.01) == math.inf  # never: censored
    with pytest.raises(ValueError):
        stats.level_reached(x, y, 1.0)


def test_the_band_holds_each_seed_at_its_end_and_gives_quartiles():
    curves = {1: (np.array([0, 10, 20]), np.array([10.0, 6.0, 2.0])),
              2: (np.array([0, 10]), np.array([20.0, 8.0])),
              3: (np.array([0, 10, 20]), np.array([30.0, 10.0, 4.0]))}
    x, q25, median, q75 = stats.curve_band(curves)
    assert x.tolist() == [0, 10, 20]
    assert median.tolist() == [20.0, 8.0, 4.0]  # seed 2 held at 8 after its end
    assert q25.tolist() == [15.0, 7.0, 3.0]
    assert q75.tolist() == [25.0, 9.0, 6.0]
    with pytest.raises(ValueError):
        stats.curve_band({1: (np.array([0, 1]), np.array([1.0]))})


def test_the_panel_figure_draws_one_panel_per_key(tmp_path):
    curve = {1: (np.array([0, 10]), np.array([10.0, 5.0])),
             2: (np.array([0, 10]), np.array([12.0, 4.0]))}
    path = stats.curve_panels_figure({"imperfection 1": {"pig": curve, "random": curve},
                                      "imperfection 3": {"pig": curve}},
                                     str(tmp_path / "f.png"), logy=True)
    from matplotlib import image
    picture = image.imread(path)
    # Two panels of 5.5 x 4.2 inches at 100 dpi.
    assert picture.shape[:2] == (420, 1100)
    with pytest.raises(ValueError):
        stats.curve_panels_figure({}, str(tmp_path / "g.png"))
