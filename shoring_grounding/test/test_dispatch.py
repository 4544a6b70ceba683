"""The dispatcher's logic on the thesis world: which query, which poses, which boxes."""

import math

import numpy as np
import pytest
from conftest import config_path

from shoring_grounding.dispatch import (
    PICK,
    PLACE,
    ArmQuery,
    DispatchError,
    NavigationQuery,
    NoMotion,
    geometric_query,
    known_obstacles,
    move_base_recovery_budget,
    path_length_m,
)
from shoring_grounding.grounding import HERE, Grounding
from shoring_grounding.transforms import Pose, inverse, transform
from shoring_grounding.world import load_world

BLOCK_SIZE = (0.10, 0.60, 0.10)


@pytest.fixture(scope="module")
def grounding():
    return Grounding(load_world(config_path("thesis_example.yaml")))


def heap_state(robot=("position", "heap", "a", 1), holding=None):
    atoms = [("block", b, "heap", 0, 0) for b in "abcde" if b != holding]
    if holding:
        atoms.append(("block", holding, "grab", 0, 0))
    if robot:
        atoms.append(robot)
    atoms += [("direction", 1, 0), ("free", 1, 1), ("free", 1, 2), ("constructing", 1)]
    return atoms


def test_move_to_goes_from_the_robot_position_to_the_target(grounding):
    query = geometric_query(grounding, heap_state(), ("moveTo", "tower", "n", 1))
    assert isinstance(query, NavigationQuery)
    np.testing.assert_allclose(query.start.matrix, grounding.world_matrix("mpos_a_1"))
    np.testing.assert_allclose(query.goal.matrix, grounding.world_matrix("mpos_t1_1"))
    assert query.goal_atom == ("position", "tower", "n", 1)
    assert query.start_atom == ("position", "heap", "a", 1)


def test_move_to_has_every_placed_block_as_a_world_obstacle(grounding):
    atoms = heap_state(robot=("position", "tower", "n", 1), holding="b")
    atoms = [a for a in atoms if a != ("block", "a", "heap", 0, 0) and a[0] != "direction"]
    atoms += [("block", "a", "tower", 1, 1), ("direction", 1, 1)]
    query = geometric_query(grounding, atoms, ("moveTo", "heap", "c", 2))
    ids = [box.id for box in query.obstacles]
    assert ids == ["block_a", "block_c", "block_d", "block_e"]  # b is in the gripper
    a = query.obstacles[0]
    np.testing.assert_allclose(a.pose.matrix, grounding.world_matrix("t1_l1_east_1"))
    assert a.size_m == pytest.approx(BLOCK_SIZE)
    np.testing.assert_allclose(
        query.obstacles[1].pose.matrix, grounding.world_matrix("h1_slot_3"), atol=1e-12
    )


def test_move_to_checks_the_arm_at_the_goal_with_the_held_block(grounding):
    # Block a on the tower, b in the gripper: seen from the goal, tower position 1, block a
    # lies 0.65 m straight ahead (the placement rule), and b travels with the arm.
    atoms = heap_state(robot=("position", "heap", "c", 1), holding="b")
    atoms = [a for a in atoms if a != ("block", "a", "heap", 0, 0) and a[0] != "direction"]
    atoms += [("block", "a", "tower", 1, 1), ("direction", 1, 1)]
    crate = known_obstacles([{"name": "crate", "x": 13.0, "y": 5.0, "size_m": [0.4, 0.4, 0.5]}])
    query = geometric_query(grounding, atoms, ("moveTo", "tower", "n", 1), None, crate)
    at_goal = query.arm_at_goal
    assert at_goal.robot_frame == "mpos_t1_1"
    assert at_goal.held_block == "b"
    assert at_goal.block_size_m == pytest.approx(BLOCK_SIZE)
    assert [box.id for box in at_goal.world_blocks] == ["block_a", "block_c", "block_d", "block_e"]
    assert at_goal.world_blocks[0].pose.position[:2] == pytest.approx((0.65, 0.0), abs=1e-9)
    goal = grounding.world_matrix("mpos_t1_1")
    [box] = at_goal.obstacles
    assert np.allclose(goal @ box.pose.matrix, crate[0].pose.matrix)
    # With an empty gripper the arm goes without a block; from the heap the same.
    query = geometric_query(grounding, heap_state(), ("moveTo", "tower", "n", 2))
    assert query.arm_at_goal.held_block is None
    assert query.arm_at_goal.robot_frame == "mpos_t1_2"


def test_move_to_without_a_robot_position_is_refused(grounding):
    with pytest.raises(DispatchError, match="no robot position"):
        geometric_query(grounding, heap_state(robot=None), ("moveTo", "tower", "n", 1))


def test_move_to_an_unknown_position_is_refused(grounding):
    with pytest.raises(DispatchError, match="names no position"):
        geometric_query(grounding, heap_state(), ("moveTo", "tower", "n", 9))


def test_put_first_from_the_matching_position_is_straight_ahead(grounding):
    atoms = heap_state(robot=("position", "tower", "n", 1), holding="a")
    query = geometric_query(grounding, atoms, ("putFirst", "a", 1, 1, 1))
    assert isinstance(query, ArmQuery)
    assert (query.operation, query.block, query.robot_frame) == (PLACE, "a", "mpos_t1_1")
    assert query.block_pose.position == pytest.approx((0.65, 0.0, 0.05), abs=1e-9)
    # the block lies across the robot's view: its length along the robot's y axis
    assert abs(math.cos(query.block_pose.yaw)) == pytest.approx(1.0)
    assert query.block_size_m == pytest.approx(BLOCK_SIZE)


def test_put_first_of_another_direction_is_not_ahead(grounding):
    atoms = heap_state(robot=("position", "tower", "n", 1), holding="a")
    query = geometric_query(grounding, atoms, ("putFirst", "a", 1, 1, 2))
    assert query.block_pose.position == pytest.approx((0.9, -0.25, 0.05), abs=1e-9)


def test_world_blocks_are_the_other_blocks_in_the_robot_frame(grounding):
    atoms = heap_state(robot=("position", "tower", "n", 3), holding="b")
    atoms = [a for a in atoms if a != ("block", "a", "heap", 0, 0) and a[0] != "direction"]
    atoms += [("block", "a", "tower", 1, 1), ("direction", 1, 1)]
    query = geometric_query(grounding, atoms, ("putParallel", "b", "a", 1, 2, 1))
    assert query.operation == PLACE
    assert query.block_pose.position == pytest.approx((0.65, 0.0, 0.05), abs=1e-9)
    boxes = {box.id: box for box in query.world_blocks}
    assert sorted(boxes) == ["block_a", "block_c", "block_d", "block_e"]
    robot = grounding.world_matrix("mpos_t1_3")
    expected_a = inverse(robot) @ grounding.world_matrix("t1_l1_east_1")
    np.testing.assert_allclose(boxes["block_a"].pose.matrix, expected_a, atol=1e-12)
    assert boxes["block_a"].pose.x == pytest.approx(1.15)  # the other slot, 0.5 m further


def test_grab_from_heap_picks_the_block_and_leaves_it_out_of_the_world(grounding):
    query = geometric_query(grounding, heap_state(), ("grabFromHeap", "a"))
    assert (query.operation, query.block, query.robot_frame) == (PICK, "a", "mpos_a_1")
    assert query.block_pose.position == pytest.approx((0.8, 0.0, 0.05), abs=1e-9)
    assert [box.id for box in query.world_blocks] == ["block_b", "block_c", "block_d", "block_e"]


def test_grab_of_a_block_not_on_the_heap_is_refused(grounding):
    atoms = heap_state(holding="a")
    with pytest.raises(DispatchError, match=r"no block\(a,heap,0,0\)"):
        geometric_query(grounding, atoms, ("grabFromHeap", "a"))


def test_put_of_a_block_not_held_is_refused(grounding):
    atoms = heap_state(robot=("position", "tower", "n", 1))
    with pytest.raises(DispatchError, match=r"no block\(a,grab,0,0\)"):
        geometric_query(grounding, atoms, ("putFirst", "a", 1, 1, 1))


def test_put_onto_a_slot_that_does_not_exist_is_refused(grounding):
    atoms = heap_state(robot=("position", "tower", "n", 1), holding="a")
    with pytest.raises(DispatchError, match=r"tpos\(t1,1,1,3\) names no position"):
        geometric_query(grounding, atoms, ("putFirst", "a", 1, 3, 1))


def test_finish_level_needs_no_geometry(grounding):
    query = geometric_query(grounding, heap_state(), ("finishLevel", 1))
    assert query == NoMotion("no geometry")


def test_unknown_action_and_wrong_arity_are_refused(grounding):
    with pytest.raises(DispatchError, match="unknown action 'fly'"):
        geometric_query(grounding, heap_state(), ("fly", "a"))
    with pytest.raises(DispatchError, match="takes 3 arguments, got 1"):
        geometric_query(grounding, heap_state(), ("moveTo", "tower"))


def test_path_length():
    assert path_length_m([(0, 0), (3, 4), (3, 5)]) == pytest.approx(6.0)
    assert path_length_m([(1, 1)]) == 0.0
    assert path_length_m([]) == 0.0


def _here_state():
    return [a for a in heap_state() if a[0] != "position"] + [HERE]


def test_move_from_here_starts_at_the_measured_pose(grounding):
    measured = Pose(transform(5.0, 6.0, 0.0, 0.3))
    query = geometric_query(grounding, _here_state(), ("moveTo", "tower", "n", 2), measured)
    assert query.start is measured and query.start_atom == HERE
    with pytest.raises(DispatchError, match="measured pose is not known"):
        geometric_query(grounding, _here_state(), ("moveTo", "tower", "n", 2))


def test_no_arm_action_starts_from_here(grounding):
    measured = Pose(transform(5.0, 6.0, 0.0, 0.3))
    with pytest.raises(DispatchError, match="stands at no named position"):
        geometric_query(grounding, _here_state(), ("grabFromHeap", "a"), measured)


def test_known_obstacles_join_navigation_and_the_arm(grounding):
    boxes = known_obstacles([{"name": "crate", "x": 13.0, "y": 5.0, "size_m": [0.4, 0.4, 0.5]}])
    assert boxes[0].pose.position == pytest.approx((13.0, 5.0, 0.25))
    query = geometric_query(grounding, heap_state(), ("moveTo", "tower", "n", 1), None, boxes)
    assert "crate" in [b.id for b in query.obstacles]
    state = heap_state(robot=("position", "tower", "n", 1), holding="a")
    query = geometric_query(grounding, state, ("putFirst", "a", 1, 1, 1), None, boxes)
    [box] = query.obstacles
    robot = grounding.world_matrix("mpos_t1_1")
    assert np.allclose(robot @ box.pose.matrix, boxes[0].pose.matrix)


@pytest.mark.parametrize(
    ("entries", "message"),
    [
        ({"x": 1}, "a list of obstacles expected"),
        ([{"x": 1.0, "y": float("nan"), "size_m": [1, 1, 1]}], r"\[0\]: key 'y' must be a finite"),
        ([{"x": 1.0, "y": 2.0, "size_m": [1, 0, 1]}], "three finite sizes > 0"),
        ([{"x": 1.0, "y": 2.0, "size_m": [1, 1, 1], "z": 3}], "unknown key"),
    ],
)
def test_bad_known_obstacles_are_named(entries, message):
    with pytest.raises(DispatchError, match=message):
        known_obstacles(entries)


# -- move_base's recovery budget (the dispatcher's ~move_timeout_s is checked against it) ----


def test_the_budget_of_move_base_defaults_two_resets_and_two_rotations():
    budget = move_base_recovery_budget({})
    assert budget.recoveries == 4
    assert budget.detection_s == pytest.approx(5.0 + 15.0)
    # five declared failures (one before each recovery, one before the abort), two rotations
    assert budget.seconds == pytest.approx(5 * 20.0 + 2 * 30.0)


def test_back_outs_and_a_long_oscillation_timeout_lengthen_the_budget():
    params = {"oscillation_timeout": 30.0, "backout_distance_m": 0.4, "planner_patience": 5.0}
    budget = move_base_recovery_budget(params)
    assert budget.recoveries == 6
    assert budget.seconds == pytest.approx(7 * 35.0 + 4 * 30.0)
    assert "recovery_time_limit_s" in budget.describe()


def test_without_recoveries_only_one_failure_is_waited_for():
    budget = move_base_recovery_budget({"recovery_behavior_enabled": False})
    assert (budget.recoveries, budget.seconds) == (0, pytest.approx(20.0))
    no_rotation = move_base_recovery_budget({"clearing_rotation_allowed": False})
    assert no_rotation.seconds == pytest.approx(3 * 20.0)


@pytest.mark.parametrize(
    "params, fragment",
    [
        ({"planner_patience": float("nan")}, "planner_patience"),
        ({"recovery_time_limit_s": -1.0}, "recovery_time_limit_s"),
        ({"controller_patience": "long"}, "controller_patience: a number"),
        ({"oscillation_timeout": True}, "oscillation_timeout: a number"),
        ({"clearing_rotation_allowed": "yes"}, "clearing_rotation_allowed: true or false"),
    ],
)
def test_a_bad_move_base_parameter_is_named(params, fragment):
    with pytest.raises(DispatchError, match=fragment):
        move_base_recovery_budget(params, "/move_base")
