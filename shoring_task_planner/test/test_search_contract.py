"""One contract every search in the registry must keep, whatever its strategy."""

import threading

import pytest
from conftest import problem_path
from plan_checks import reaches_goal, replay
from shoring_common.terms import parse_atom

from shoring_task_planner.domains import shoring
from shoring_task_planner.problem_io import load_problem
from shoring_task_planner.search import SEARCHES, SearchLimits, SearchOptions, Verdict
from shoring_task_planner.strips import State

PROBLEMS = [
    "shoring_table6_1_variant2.yaml",
    "shoring_table6_1_variant4.yaml",
    "logistics_table6_3_variant1.yaml",
    "logistics_table6_3_variant2.yaml",
]
ALL = SearchOptions.parse("length,toggle,action")
THESIS_SEARCHES = ("dfs", "id", "pid")
# pid calls the verifier in its worker processes, so a verifier that records its calls in
# this process sees none of them (its counts are checked against id's in
# test_parallel_deepening.py).
IN_PROCESS = sorted(set(SEARCHES) - {"pid"})


def _states_along(problem, plan):
    return [
        State.from_atoms(problem.domain, tuple(replay(problem, plan[:i]))) for i in range(len(plan))
    ]


@pytest.mark.parametrize("search", sorted(SEARCHES))
@pytest.mark.parametrize("name", PROBLEMS)
def test_found_plans_are_valid_and_within_the_bound(search, name):
    problem = load_problem(problem_path(name))
    result = SEARCHES[search](problem, ALL, shoring.ThesisPlacementRule())
    assert result.found
    assert len(result.plan) <= problem.length_bound + 1
    assert reaches_goal(problem, result.plan)
    assert result.planning_steps > 0
    if search in THESIS_SEARCHES:  # the thesis checks every candidate
        assert result.geometric_checks >= len(result.plan)
    else:  # one check per grounded query of the plan's geometric actions, at least
        rule, states = shoring.ThesisPlacementRule(), _states_along(problem, result.plan)
        keys = {
            rule.query_key(state, action)
            for state, action in zip(states, result.plan)
            if action[0] not in problem.domain.unchecked
        }
        assert result.geometric_checks >= len(keys)


@pytest.mark.parametrize("search", sorted(SEARCHES))
def test_no_plan_within_a_short_bound(search):
    problem = load_problem(problem_path("shoring_table6_1_variant4.yaml"))
    result = SEARCHES[search](problem, ALL, None, length_bound=10)
    assert result.status == "exhausted" and not result.plan
    assert "10" in result.message


@pytest.mark.parametrize("search", IN_PROCESS)
def test_every_planned_action_was_verified_and_rejections_are_avoided(search):
    problem = load_problem(problem_path("shoring_table6_1_variant2.yaml"))
    seen, lock = [], threading.Lock()
    forbidden = parse_atom("putFirst(a,1,1,1)")

    def verifier(state, action):
        with lock:
            seen.append(action)
        return Verdict(action != forbidden, "blocked")

    result = SEARCHES[search](problem, ALL, verifier)
    assert result.found and forbidden not in result.plan
    assert {a for a in result.plan if a[0] not in problem.domain.unchecked} <= set(seen)
    assert result.geometric_checks == len(seen)
    assert result.rejected >= 1


@pytest.mark.parametrize("search", THESIS_SEARCHES)
def test_time_cap_stops_the_search(search):
    problem = load_problem(problem_path("shoring_table6_1_variant4.yaml"))
    rule = shoring.ThesisPlacementRule()
    limits = SearchLimits(max_seconds=0.2)
    result = SEARCHES[search](problem, SearchOptions.parse("length"), rule, limits=limits)
    assert result.status == "capped" and "time cap" in result.message


def test_rejecting_a_tower_position_turns_the_first_level():
    # Thesis 6.2, environment 3: an obstacle under slot 1 of direction 1 forces direction 2.
    problem = load_problem(problem_path("shoring_table6_1_variant4.yaml"))
    rule = shoring.ThesisPlacementRule()

    def obstacle_under_direction_1(state, action):
        if action[0] == "putFirst" and action[2] == 1 and action[4] == 1:
            return Verdict(False, "obstacle under the tower")
        return rule(state, action)

    result = SEARCHES["dfs"](problem, ALL, obstacle_under_direction_1)
    puts = [a for a in result.plan if a[0] == "putFirst"]
    assert result.found and len(result.plan) == 18
    assert puts[0][2:] == (1, 1, 2)  # level 1, slot 1, direction 2
    assert puts[1][2:] == (2, 1, 1)


def test_caching_verifier_asks_each_distinct_pair_once_and_keeps_the_counts():
    from shoring_task_planner.verifiers import CachingVerifier

    problem = load_problem(problem_path("shoring_table6_1_variant3.yaml"))
    asked, rule = [], shoring.ThesisPlacementRule()

    def counting_rule(state, action):
        asked.append((state.as_set(), action))
        return rule(state, action)

    cached = CachingVerifier(counting_rule)
    result = SEARCHES["dfs"](problem, SearchOptions.parse("length,toggle"), cached)
    assert result.planning_steps == 347_912  # the thesis's count does not change
    assert cached.calls == len(asked) == len(set(asked)) == 190
    assert cached.hits + cached.calls == result.geometric_checks == 78_373
