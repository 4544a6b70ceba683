"""make_problem: generated shoring problems load, validate their numbers and plan."""

import pytest

from shoring_task_planner.generate import make_problem_text
from shoring_task_planner.make_problem_cli import main
from shoring_task_planner.problem_io import load_problem, load_problem_text
from shoring_task_planner.search import SearchOptions, run_search


def test_generated_problem_has_the_asked_sizes(tmp_path):
    out = tmp_path / "tower.yaml"
    assert main(["--levels", "10", "--tower-positions", "8", str(out)]) == 0
    problem = load_problem(str(out))
    spec = problem.parameters["tower"]
    assert spec.height == 10 and spec.blocks_per_level == 2 and len(spec.blocks) == 20
    assert spec.robot_positions == 8 and spec.grab_positions == 2
    assert problem.goal == (("done", 10),)
    assert problem.length_bound == 4 * 20 + 10  # eq. 5.9: 90 actions


def test_infeasible_positions_are_left_out_and_planned_around(tmp_path):
    text = make_problem_text(2, 2, 4, 1, ["possiblePos(tower,n,3)"])
    problem = load_problem_text(text, "generated.yaml")
    assert ("possiblePos", "tower", "n", 3) not in problem.init
    assert ("possiblePos", "tower", "n", 4) in problem.init
    result = run_search("gbfs", problem, SearchOptions.parse("none"), None)
    assert result.found
    assert ("moveTo", "tower", "n", 3) not in result.plan


def test_small_generated_tower_plans_with_the_thesis_search():
    problem = load_problem_text(make_problem_text(2, 2, 4, 2), "generated.yaml")
    result = run_search("dfs", problem, SearchOptions.parse("length,toggle,action"), None)
    assert result.found and len(result.plan) == 18


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["--levels", "0"], "argument --levels: must be in [1, 200], got 0"),
        (["--levels", "nan"], "argument --levels: must be an integer, got 'nan'"),
        (["--levels", "2", "--per-level", "4"], "argument --per-level: must be in [2, 3]"),
        (["--levels", "2", "--grab-positions", "5"], "argument --grab-positions"),
        (["--levels", "2", "--per-level", "3", "--tower-positions", "4"], "[6, 16]"),
        (["--levels", "2", "--infeasible", "block(a,heap,0,0)"], "only possiblePos"),
        (["--levels", "2", "--infeasible", "possiblePos(tower,n,9)"], "not a position"),
        (["--levels", "2", "--infeasible", "possiblePos(tower,n,1)"], "where the robot starts"),
        (["--levels", "2", "--infeasible", "possiblePos(tower"], "--infeasible"),
    ],
)
def test_bad_arguments_exit_2_naming_the_flag(tmp_path, capsys, args, fragment):
    with pytest.raises(SystemExit) as exit_info:
        main([*args, str(tmp_path / "out.yaml")])
    assert exit_info.value.code == 2
    assert fragment in capsys.readouterr().err
    assert not (tmp_path / "out.yaml").exists()
