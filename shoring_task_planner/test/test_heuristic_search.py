"""The ground task, the relaxed heuristics and the heuristic searches (A*, GBFS, weighted A*)."""

import json
import math
import random

import pytest
from conftest import problem_path
from plan_checks import reaches_goal, replay
from shoring_common.terms import format_term, parse_atom

from shoring_task_planner.cli import main
from shoring_task_planner.domains import shoring
from shoring_task_planner.grounding import ground
from shoring_task_planner.heuristics import make_heuristic
from shoring_task_planner.problem_io import load_problem
from shoring_task_planner.search import (
    SearchLimits,
    SearchOptions,
    Verdict,
    check_weight,
    run_search,
)
from shoring_task_planner.search.common import CompiledProblem
from shoring_task_planner.strips import State, apply_effects

NONE = SearchOptions.parse("none")
RULE = shoring.ThesisPlacementRule()
# Shortest plans: logistics (THESIS_REPRODUCTION.md, point 2), shoring 4N + N/2.
OPTIMAL = {
    "logistics_table6_3_variant1.yaml": 10,
    "logistics_table6_3_variant2.yaml": 7,
    "logistics_table6_3_variant3.yaml": 10,
    "shoring_table6_1_variant2.yaml": 9,
    "shoring_table6_1_variant4.yaml": 18,
}


def _lifted_successors(compiled, table):
    """Successors by the thesis's compiled matchers, as (action, state as a set)."""
    found = set()
    for _, match in compiled.matchers:
        for action, deletes, adds in match(table):
            found.add(
                (action, frozenset(a for s in apply_effects(table, deletes, adds) for a in s))
            )
    return found


@pytest.mark.parametrize(
    "name, walks",
    [
        ("shoring_table6_1_variant4.yaml", 15),
        ("jenga_two_levels.yaml", 5),
        ("logistics_table6_3_variant3.yaml", 15),
    ],
)
def test_ground_successors_equal_the_thesis_matchers_on_random_walks(name, walks):
    problem = load_problem(problem_path(name))
    compiled, task = CompiledProblem(problem), ground(problem)
    rng = random.Random(7)
    compared = 0
    for _ in range(walks):
        table = compiled.initial
        for _ in range(25):
            state = frozenset(a for s in table for a in s)
            if task.goal_reached(state):
                assert compiled.goal(table)
                break
            assert not compiled.goal(table)
            ground_successors = {(op.action, op.apply(state)) for op in task.applicable(state)}
            assert ground_successors == _lifted_successors(compiled, table)
            compared += 1
            options = [
                (action, deletes, adds)
                for _, match in compiled.matchers
                for action, deletes, adds in match(table)
            ]
            if not options:
                break
            _, deletes, adds = rng.choice(options)
            table = apply_effects(table, deletes, adds)
    assert compared > 4 * walks


def test_ground_task_keeps_underscore_preconditions_as_alternatives():
    task = ground(load_problem(problem_path("shoring_table6_1_variant4.yaml")))
    put = next(op for op in task.operators if op.action == parse_atom("putFirst(a,1,1,1)"))
    at_tower = {parse_atom(f"position(tower,n,{i})") for i in range(1, 5)}
    assert at_tower in [set(options) for options in put.pre_any]
    assert parse_atom("block(b,tower,1,2)") in put.negative  # block(_,tower,LEVEL,_)
    # putParallel with direction 0 needs direction(L,0) and forbids it: not grounded.
    assert not [op for op in task.operators if op.action[0] == "putParallel" and op.action[5] == 0]


@pytest.mark.parametrize("name", sorted(OPTIMAL))
def test_hmax_is_admissible_and_below_hadd_and_hff_below_hadd(name):
    problem = load_problem(problem_path(name))
    task = ground(problem)
    hmax, hadd, hff = (make_heuristic(h, task) for h in ("hmax", "hadd", "hff"))
    result = run_search("astar", problem, NONE, None, heuristic="hmax")
    assert result.found and len(result.plan) == OPTIMAL[name]
    # Along the optimal plan, hmax never exceeds the remaining length.
    state = task.initial
    for i, action in enumerate(result.plan):
        remaining = len(result.plan) - i
        assert 0 < hmax(state) <= remaining
        assert hmax(state) <= hadd(state) and hff(state) <= hadd(state)
        op = next(o for o in task.applicable(state) if o.action == action)
        state = op.apply(state)
    assert task.goal_reached(state)
    assert hmax(state) == hadd(state) == hff(state) == 0


def test_a_goal_that_cannot_be_reached_has_infinite_heuristic_and_no_plan():
    problem = load_problem(problem_path("logistics_table6_3_variant1.yaml"))
    import dataclasses

    unreachable = dataclasses.replace(problem, goal=(parse_atom("package(a,city9,1)"),))
    task = ground(unreachable)
    for name in ("hmax", "hadd", "hff"):
        assert make_heuristic(name, task)(task.initial) == math.inf
    for search in ("astar", "gbfs", "wastar"):
        result = run_search(search, unreachable, NONE, None)
        assert result.status == "exhausted" and not result.plan


@pytest.mark.parametrize("search", ["astar", "gbfs", "wastar"])
@pytest.mark.parametrize("heuristic", ["hmax", "hadd", "hff"])
def test_every_search_and_heuristic_plans_the_demo_tower(search, heuristic):
    problem = load_problem(problem_path("shoring_table6_1_variant2.yaml"))
    result = run_search(search, problem, NONE, RULE, heuristic=heuristic)
    assert result.found and reaches_goal(problem, result.plan)
    assert result.extra["heuristic"] == heuristic
    assert result.expansions == result.planning_steps > 0
    assert result.options.names() == ()  # no thesis optimization was used
    if search == "astar" and heuristic == "hmax":
        assert len(result.plan) == 9


def test_astar_with_hmax_proves_the_thesis_length_of_variant_4_is_optimal():
    problem = load_problem(problem_path("shoring_table6_1_variant4.yaml"))
    # Plans of at most 17 actions (bound 16) do not exist: A* with hmax proves it.
    result = run_search("astar", problem, SearchOptions.parse("length"), RULE, length_bound=16)
    assert result.status == "exhausted" and "17 actions" in result.message


def test_rejected_puts_are_planned_around():
    problem = load_problem(problem_path("shoring_table6_1_variant4.yaml"))

    def obstacle_under_direction_1(state, action):
        if action[0] == "putFirst" and action[2] == 1 and action[4] == 1:
            return Verdict(False, "obstacle under the tower")
        return RULE(state, action)

    result = run_search("gbfs", problem, NONE, obstacle_under_direction_1)
    puts = [a for a in result.plan if a[0] == "putFirst"]
    assert result.found and reaches_goal(problem, result.plan)
    assert puts[0][2] == 1 and puts[0][4] == 2
    assert result.rejected >= 1
    for state_atoms, action in _states_along(problem, result.plan):
        assert RULE(State.from_atoms(problem.domain, state_atoms), action).feasible


def _states_along(problem, plan):
    for i, action in enumerate(plan):
        yield tuple(replay(problem, plan[:i])), action


def test_time_cap_stops_a_heuristic_search():
    problem = load_problem(problem_path("jenga_two_levels.yaml"))

    def no_second_block(state, action):
        return Verdict(action[0] != "putParallel", "never")

    for search in ("astar", "gbfs", "wastar"):
        result = run_search(
            search, problem, NONE, no_second_block, limits=SearchLimits(max_seconds=0.2)
        )
        assert result.status == "capped" and "time cap" in result.message


@pytest.mark.parametrize("weight", [float("nan"), float("inf"), 0.5, "x"])
def test_bad_weights_are_refused(weight):
    with pytest.raises(ValueError, match="weight"):
        check_weight(weight)


def test_run_search_refuses_settings_a_search_does_not_take():
    problem = load_problem(problem_path("shoring_table6_1_variant2.yaml"))
    with pytest.raises(ValueError, match="heuristic applies to the searches astar, gbfs, wastar"):
        run_search("dfs", problem, heuristic="hff")
    with pytest.raises(ValueError, match="weight applies to the searches wastar"):
        run_search("astar", problem, weight=2)
    with pytest.raises(ValueError, match="unknown heuristic"):
        run_search("astar", problem, heuristic="lmcut2")


def test_cli_plans_with_astar_and_reports_expansions(capsys):
    status = main(
        [
            problem_path("shoring_table6_1_variant4.yaml"),
            "--search",
            "wastar",
            "--weight",
            "1.5",
            "--heuristic",
            "hadd",
            "--opt",
            "none",
            "--verifier",
            "thesis",
            "--json",
        ]
    )
    summary = json.loads(capsys.readouterr().out)
    assert status == 0 and summary["length"] == 18
    assert summary["search"] == "wastar" and summary["heuristic"] == "hadd"
    assert summary["expansions"] == summary["planning_steps"] > 0
    assert summary["plan"][0].startswith("moveTo(heap,")


def test_cli_json_of_dfs_has_expansions_and_the_thesis_counts(capsys):
    main([problem_path("shoring_table6_1_variant4.yaml"), "--verifier", "thesis", "--json"])
    summary = json.loads(capsys.readouterr().out)
    assert summary["planning_steps"] == 92 and summary["geometric_checks"] == 31
    assert 0 < summary["expansions"] <= 92 // 5 + 18


@pytest.mark.parametrize(
    "args, flag",
    [
        (["--search", "dfs", "--heuristic", "hff"], "--heuristic"),
        (["--search", "astar", "--weight", "2"], "--weight"),
        (["--search", "wastar", "--weight", "nan"], "--weight"),
        (["--search", "wastar", "--weight", "0.5"], "--weight"),
        (["--search", "astar", "--heuristic", "lmcut2"], "--heuristic"),
        (["--search", "bfs"], "--search"),
    ],
)
def test_cli_bad_search_settings_exit_2_naming_the_flag(capsys, args, flag):
    with pytest.raises(SystemExit) as exit_info:
        main([problem_path("shoring_table6_1_variant4.yaml"), *args])
    assert exit_info.value.code == 2
    assert f"argument {flag}" in capsys.readouterr().err


def test_plans_print_in_prolog_syntax():
    problem = load_problem(problem_path("logistics_table6_3_variant2.yaml"))
    result = run_search("gbfs", problem, NONE, None)
    assert all(parse_atom(format_term(a)) == a for a in result.plan)
