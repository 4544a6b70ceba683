"""Parallel iterative deepening (pid): the plan and counts of id, from parallel processes."""

import json

import pytest
from conftest import problem_path

from shoring_task_planner.cli import main
from shoring_task_planner.domains.shoring import ThesisPlacementRule
from shoring_task_planner.problem_io import load_problem
from shoring_task_planner.search import SearchOptions, parallel_iterative_deepening, run_search


@pytest.mark.parametrize("workers", [1, 2, 3])
def test_pid_finds_the_plan_of_id_table_6_4(workers):
    problem = load_problem(problem_path("logistics_table6_3_variant3.yaml"))
    sequential = run_search("id", problem)
    parallel = run_search("pid", problem, workers=workers)
    assert parallel.found and parallel.plan == sequential.plan
    assert parallel.length_bound == sequential.length_bound == 9
    assert parallel.planning_steps == sequential.planning_steps
    assert [i.planning_steps for i in parallel.iterations] == [
        i.planning_steps for i in sequential.iterations
    ]


def test_pid_with_the_thesis_rule_in_its_workers():
    problem = load_problem(problem_path("shoring_table6_1_variant4.yaml"))
    sequential = run_search("id", problem, verifier=ThesisPlacementRule(), length_bound=18)
    parallel = run_search(
        "pid", problem, verifier=ThesisPlacementRule(), length_bound=18, workers=2
    )
    assert parallel.plan == sequential.plan
    assert parallel.geometric_checks == sequential.geometric_checks
    assert parallel.rejected == sequential.rejected > 0


def test_pid_reports_no_plan_within_the_bound():
    problem = load_problem(problem_path("logistics_table6_3_variant3.yaml"))
    result = run_search("pid", problem, length_bound=5, workers=2)
    assert result.status == "exhausted"
    assert "no plan with at most 6 actions (bounds 1..5 tried)" in result.message
    assert [i.length_bound for i in result.iterations] == [1, 2, 3, 4, 5]


def test_pid_worker_count_is_checked():
    problem = load_problem(problem_path("logistics_table6_3_variant1.yaml"))
    with pytest.raises(ValueError, match="workers must be an integer in \\[1, 64\\]"):
        run_search("pid", problem, workers=0)
    with pytest.raises(ValueError, match="workers applies to the searches pid, not id"):
        run_search("id", problem, workers=2)


def test_cli_pid_and_workers_flag(capsys):
    path = problem_path("logistics_table6_3_variant1.yaml")
    assert main([path, "--search", "pid", "--workers", "2", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["search"] == "pid" and summary["length"] == 10
    assert summary["iterations"][-1]["found"]
    with pytest.raises(SystemExit) as stop:
        main([path, "--search", "dfs", "--workers", "2"])
    assert stop.value.code == 2
    assert "--workers: applies to --search pid, not dfs" in capsys.readouterr().err


def test_options_other_than_length_pass_through():
    problem = load_problem(problem_path("logistics_table6_3_variant1.yaml"))
    options = SearchOptions.parse("toggle")
    sequential = run_search("id", problem, options)
    parallel = run_search("pid", problem, options, workers=2)
    assert parallel.plan == sequential.plan
    assert parallel.planning_steps == sequential.planning_steps


def test_bounds_above_a_plan_are_stopped_and_the_smallest_bound_wins():
    """Bounds 8-12 start at once; plans exist from bound 9 on, so the runs above the first
    plan found are stopped, and the result is still bound 9's plan."""
    problem = load_problem(problem_path("logistics_table6_3_variant1.yaml"))
    sequential = run_search("id", problem, length_bound=12)
    for _ in range(3):
        parallel = parallel_iterative_deepening(problem, length_bound=12, start=8, workers=5)
        assert parallel.found and parallel.plan == sequential.plan
        assert [i.length_bound for i in parallel.iterations] == [8, 9]
        assert parallel.iterations[1].planning_steps == sequential.iterations[-1].planning_steps
