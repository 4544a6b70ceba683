"""The shoring domain: listings 5.1-5.11, the thesis's counts (table 6.2) and its plan (5.13)."""

import pytest
from conftest import problem_path
from plan_checks import reaches_goal
from shoring_common.terms import format_term, parse_atom

from shoring_task_planner.domains import shoring
from shoring_task_planner.problem_io import load_problem
from shoring_task_planner.search import SearchLimits, SearchOptions, depth_first

ALL = SearchOptions.parse("length,toggle,action")
RULE = shoring.ThesisPlacementRule()


def _variant(n):
    return load_problem(problem_path(f"shoring_table6_1_variant{n}.yaml"))


def test_initial_state_follows_listings_5_1_to_5_4():
    spec = shoring.TowerSpec(blocks=("a", "b"), height=1, grab_positions=2)
    text = [format_term(a) for a in shoring.initial_state(spec)]
    assert text == [
        "position(tower,n,1)",
        "possiblePos(tower,n,1)",
        "possiblePos(tower,n,2)",
        "possiblePos(tower,n,3)",
        "possiblePos(tower,n,4)",
        "possiblePos(heap,a,1)",
        "possiblePos(heap,a,2)",
        "possiblePos(heap,b,1)",
        "possiblePos(heap,b,2)",
        "block(a,heap,0,0)",
        "block(b,heap,0,0)",
        "free(1,1)",
        "free(1,2)",
        "direction(1,0)",
        "possibleDir(1)",
        "possibleDir(2)",
        "constructing(1)",
        "done(0)",
    ]


@pytest.mark.parametrize(
    "k, height, expected", [(2, 1, 9), (2, 2, 18), (2, 3, 27), (3, 2, 26), (3, 1, 13)]
)
def test_ideal_length_is_eq_5_9_generalised(k, height, expected):
    blocks = tuple(f"b{i}" for i in range(k * height))
    assert shoring.TowerSpec(blocks, height, blocks_per_level=k).ideal_length() == expected


def test_operator_order_reproduces_the_thesis():
    assert [op.name for op in shoring.domain().operators] == [
        "grabFromHeap",
        "putFirst",
        "putParallel",
        "finishLevel",
        "moveTo",
    ]


@pytest.mark.parametrize(
    "variant, options, steps",
    [
        (1, "length", 41),
        (1, "length,toggle", 41),
        (1, "length,toggle,action", 41),
        (2, "length", 41),
        (2, "length,toggle", 41),
        (2, "length,toggle,action", 41),
        (3, "length,toggle", 347_912),
        (3, "length,toggle,action", 92),
        (4, "length,toggle,action", 92),
    ],
)
def test_table_6_2_cells(variant, options, steps):
    problem = _variant(variant)
    result = depth_first(problem, SearchOptions.parse(options), RULE)
    assert result.found
    assert result.planning_steps == steps
    assert len(result.plan) == problem.length_bound
    assert reaches_goal(problem, result.plan)


def test_variants_1_and_2_terminate_without_optimizations():
    # THESIS_REPRODUCTION: the thesis marks these as not terminating; with the operator order
    # that gives 41 they terminate, because grabFromHeap removes the heap positions.
    for variant in (1, 2):
        result = depth_first(_variant(variant), SearchOptions.parse("none"), RULE)
        assert (result.status, result.planning_steps, len(result.plan)) == ("found", 41, 9)


def test_variant_3_without_optimizations_runs_away():
    result = depth_first(
        _variant(3), SearchOptions.parse("none"), RULE, limits=SearchLimits(max_depth=300)
    )
    assert result.status == "runaway"
    assert "depth reached 300" in result.message


def test_variant_4_plan_is_listing_5_13_with_the_rule_of_6_1():
    result = depth_first(_variant(4), ALL, RULE)
    plan = [format_term(a) for a in result.plan]
    assert plan == [
        "moveTo(heap,a,1)",
        "grabFromHeap(a)",
        "moveTo(tower,n,1)",
        "putFirst(a,1,1,1)",
        "moveTo(heap,b,1)",
        "grabFromHeap(b)",
        "moveTo(tower,n,3)",
        "putParallel(b,a,1,2,1)",
        "finishLevel(1)",
        "moveTo(heap,c,1)",
        "grabFromHeap(c)",
        "moveTo(tower,n,2)",
        "putFirst(c,2,1,2)",
        "moveTo(heap,d,1)",
        "grabFromHeap(d)",
        "moveTo(tower,n,4)",
        "putParallel(d,c,2,2,2)",
        "finishLevel(2)",
    ]
    assert result.geometric_checks == 31 and result.rejected == 7


@pytest.mark.parametrize(
    "position, placed", [(1, (1, 1)), (2, (2, 1)), (3, (1, 2)), (4, (2, 2)), (6, (2, 3))]
)
def test_placement_rule_positions(position, placed):
    assert shoring.slot_reachable_from(position) == placed


@pytest.mark.parametrize(
    "positions, placed",
    [
        (4, [(1, 1), (2, 1), (1, 2), (2, 2)]),
        (8, [(1, 1), None, (2, 1), None, (1, 2), None, (2, 2), None]),
        (6, [(1, 1), None, None, (1, 2), None, None]),
    ],
)
def test_placement_rule_of_other_position_counts_follows_the_grounding(positions, placed):
    # Position n stands at the angle 2 pi (n - 1) / P and places the slot straight ahead.
    assert [shoring.slot_reachable_from(n, positions) for n in range(1, positions + 1)] == placed
    spec = shoring.TowerSpec(("a", "b"), 1, robot_positions=positions)
    rule = shoring.ThesisPlacementRule.for_problem(shoring.problem(spec))
    assert [rule.slot_of(n) for n in range(1, positions + 1)] == placed
    sixteen = [shoring.slot_reachable_from(n, 16) for n in range(1, 17)]
    assert [n for n, s in enumerate(sixteen, start=1) if s] == [1, 5, 9, 13]


def test_placement_rule_from_a_diagonal_position_places_nothing():
    spec = shoring.TowerSpec(("a", "b"), 1, robot_positions=8)
    problem = shoring.problem(spec, init=_at_tower_holding_a(spec, 2))
    rule = shoring.ThesisPlacementRule.for_problem(problem)
    state = problem.initial_state()
    for action in ("putFirst(a,1,1,1)", "putFirst(a,1,1,2)", "putFirst(a,1,2,1)"):
        verdict = rule(state, parse_atom(action))
        assert not verdict.feasible
        assert verdict.reason == "from position(tower,n,2) no slot can be placed (it faces none)"
    problem3 = shoring.problem(spec, init=_at_tower_holding_a(spec, 3))
    assert rule(problem3.initial_state(), parse_atom("putFirst(a,1,1,2)")).feasible


def _at_tower_holding_a(spec, position):
    state = [a for a in shoring.initial_state(spec) if a[0] != "position"]
    state = [a for a in state if a != ("block", "a", "heap", 0, 0)]
    return [("position", "tower", "n", position), ("block", "a", "grab", 0, 0)] + state


def test_placement_rule_rejects_with_a_reason():
    problem = _variant(4)
    state = problem.initial_state()
    verdict = RULE(state, parse_atom("putFirst(a,1,1,2)"))
    assert not verdict.feasible
    assert "position(tower,n,1)" in verdict.reason
    assert RULE(state, parse_atom("putFirst(a,1,1,1)")).feasible
    assert RULE(state, parse_atom("moveTo(heap,a,1)")).feasible


def test_jenga_tower_of_two_levels():
    problem = load_problem(problem_path("jenga_two_levels.yaml"))
    result = depth_first(problem, ALL, RULE)
    assert result.found and len(result.plan) == 26
    assert reaches_goal(problem, result.plan)
    final_blocks = [a for a in result.plan if a[0] in ("putFirst", "putParallel")]
    assert len(final_blocks) == 6


def _physical_tower(plan):
    """Block -> (level, slot, direction) from the put actions of a plan."""
    tower, directions = {}, {}
    for action in plan:
        if action[0] == "putFirst":
            _, block, level, slot, direction = action
            directions[level] = direction
            tower[block] = (level, slot, direction)
        elif action[0] == "putParallel":
            _, block, _, level, slot, direction = action
            tower[block] = (level, slot, direction)
    return tower, directions


@pytest.mark.parametrize("k, height", [(2, 1), (2, 2), (2, 3), (3, 1), (3, 2)])
def test_plans_build_a_valid_tower(k, height):
    blocks = tuple(f"b{i}" for i in range(k * height))
    problem = shoring.problem(shoring.TowerSpec(blocks, height, k, 2 * k, 1))
    result = depth_first(problem, ALL, RULE)
    assert result.found and reaches_goal(problem, result.plan)
    tower, directions = _physical_tower(result.plan)
    assert sorted(tower) == sorted(blocks)  # every block placed once
    for level in range(1, height + 1):  # k distinct slots, one direction per level
        on_level = [v for v in tower.values() if v[0] == level]
        assert sorted(slot for _, slot, _ in on_level) == list(range(1, k + 1))
        assert {d for _, _, d in on_level} == {directions[level]}
        if level > 1:
            assert directions[level] != directions[level - 1]  # eq. 4.18
