"""The inverse (measured pose -> abstract position) and the grounding of planner states."""

import math

import pytest
from conftest import config_path
from shoring_common.terms import parse_atom

from shoring_grounding.grounding import Grounding, GroundingError
from shoring_grounding.transforms import transform
from shoring_grounding.world import load_world
from shoring_task_planner.domains import shoring
from shoring_task_planner.search import SearchOptions, depth_first
from shoring_task_planner.strips import apply_effects


@pytest.fixture(scope="module")
def grounding():
    return Grounding(load_world(config_path("thesis_example.yaml")))


def test_every_robot_position_is_found_again(grounding):
    for atom in [("position", "tower", "n", n) for n in range(1, 5)] + [
        ("position", "heap", b, i) for b in "abcde" for i in (1, 2)
    ]:
        matrix = grounding.world_matrix(grounding.robot_frame_of(atom))
        assert grounding.locate_robot(matrix) == atom


def test_robot_within_tolerance_and_outside(grounding):
    exact = grounding.world_matrix("mpos_t1_3")
    nudged = exact @ transform(0.05, -0.04, 0.0, 0.1)
    assert grounding.locate_robot(nudged, 0.1, 0.2) == ("position", "tower", "n", 3)
    assert grounding.locate_robot(exact @ transform(0.3, 0, 0, 0), 0.1, 0.2) is None
    assert grounding.locate_robot(exact @ transform(0, 0, 0, 0.5), 0.1, 0.2) is None


def test_block_turned_by_pi_is_the_same_slot(grounding):
    slot = grounding.world_matrix("t1_l2_north_2")
    assert grounding.locate_block(slot @ transform(0, 0, 0, math.pi)) == ("tpos", "t1", 2, 2, 2)
    assert grounding.locate_block(grounding.world_matrix("h1_slot_4")) == ("hpos", "h1", 4)
    assert grounding.locate_block(slot @ transform(0.2, 0, 0, 0)) is None


def _state_after(plan_prefix):
    problem = shoring.problem(shoring.TowerSpec(("a", "b", "c", "d"), 2))
    result = depth_first(problem, SearchOptions(), shoring.ThesisPlacementRule())
    table = problem.initial_state().table
    # replay the first actions with the planner's own matcher
    from shoring_task_planner.search import CompiledProblem

    compiled = CompiledProblem(problem)
    for action in result.plan[:plan_prefix]:
        for _name, match in compiled.matchers:
            found = [e for e in match(table) if e[0] == action]
            if found:
                table = apply_effects(table, found[0][1], found[0][2])
                break
    from shoring_task_planner.strips import State

    return State(problem.domain, table).atoms(), result.plan


def test_ground_a_state_half_way_up_the_tower(grounding):
    atoms, plan = _state_after(13)  # up to putFirst(c,2,1,2)
    state = grounding.ground_state(atoms)
    assert state.robot_atom == ("position", "tower", "n", 2)
    assert state.directions == {1: 1, 2: 2}
    assert {b: p.where for b, p in state.blocks.items()} == {
        "a": "tower",
        "b": "tower",
        "c": "tower",
        "d": "heap",
    }
    assert state.blocks["c"].frame == "t1_l2_north_1"
    a = state.blocks["a"].pose
    assert (a.x, a.y) == pytest.approx((13.1768, 4.8232), abs=5e-5)
    assert state.heap.position == pytest.approx((4.0, 4.0, 0.0))


def test_a_grasped_block_is_in_the_gripper(grounding):
    state = grounding.ground_state(
        [parse_atom("block(a,grab,0,0)"), parse_atom("position(heap,a,1)")]
    )
    assert state.blocks["a"].where == "gripper" and state.blocks["a"].pose is None


def test_state_errors_name_the_atom(grounding):
    with pytest.raises(GroundingError, match="level 2 has no direction"):
        grounding.ground_state([parse_atom("block(a,tower,2,1)")])
    with pytest.raises(GroundingError, match="unknown block 'z'"):
        grounding.ground_state([parse_atom("block(z,heap,0,0)")])
    with pytest.raises(GroundingError, match="two robot positions"):
        grounding.ground_state(
            [parse_atom("position(tower,n,1)"), parse_atom("position(tower,n,2)")]
        )
