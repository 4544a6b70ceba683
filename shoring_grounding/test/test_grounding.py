"""Thesis 4.3: the worked examples, every equation, both tower types and both directions."""

import math

import numpy as np
import pytest
from conftest import config_path

from shoring_grounding.grounding import Grounding, GroundingError
from shoring_grounding.transforms import inverse, transform
from shoring_grounding.world import load_world, load_world_text

THESIS = config_path("thesis_example.yaml")


@pytest.fixture(scope="module")
def grounding():
    return Grounding(load_world(THESIS))


def _world(**tower):
    text = open(THESIS).read()
    for key, value in tower.items():
        text = text.replace(f"  {key}: ", f"  {key}: {value}  # ", 1)
    return Grounding(load_world_text(text, "variant.yaml"))


def test_t1_frame_is_the_thesis_matrix(grounding):
    c = math.cos(-math.pi / 4)
    expected = np.array([[c, c, 0, 13], [-c, c, 0, 5], [0, 0, 1, 0], [0, 0, 0, 1]])
    np.testing.assert_allclose(grounding.world_matrix("t1"), expected, atol=1e-12)


def test_worked_example_block_a_east_slot_1(grounding):
    # 4.3.1: pos(a, tpos(t1, 1, East, 1)) lands at (13.1768, 4.8232)
    pose = grounding.pose(grounding.resolve("tpos(t1,1,east,1)"))
    assert pose.x == pytest.approx(13.1768, abs=5e-5)
    assert pose.y == pytest.approx(4.8232, abs=5e-5)
    assert pose.z == pytest.approx(0.05)  # the centre of a 0.10 m block on level 1
    assert pose.yaw == pytest.approx(-math.pi / 4)


def test_block_in_t1_frame_is_eq_4_34(grounding):
    np.testing.assert_allclose(grounding.tower_slot(1, "east", 1), transform(0.25, 0, 0.05, 0))


def test_worked_example_robot_position_1(grounding):
    # 4.3.2: mpos(t1, 1) is 0.9 m from the tower's centre, on the side of block a
    local = grounding.tower_robot_position(1)
    assert local[:3, 3] == pytest.approx([0.9, 0.0, 0.0])
    pose = grounding.pose("mpos_t1_1")
    assert (pose.x, pose.y) == pytest.approx(
        (13 + 0.9 * math.cos(-math.pi / 4), 5 - 0.9 * math.sin(math.pi / 4))
    )


def test_block_in_robot_frame_faces_the_robot(grounding):
    # The robot faces the tower, so block a is 0.65 m ahead of it (0.9 - 0.25).
    block = grounding.world_matrix("t1_l1_east_1")
    pose = grounding.end_effector_pose("mpos_t1_1", block)
    assert pose.position == pytest.approx((0.65, 0.0, 0.05))
    assert pose.quaternion == pytest.approx((1.0, 0.0, 0.0, 0.0))  # eq. 4.50: q = [0 1 0 0]


def test_thesis_literal_robot_yaw_gives_its_minus_0_65():
    # With the thesis's T_r1 (no rotation), the block lies behind the robot: x = -0.65.
    literal = _world(robot_faces_tower="false")
    block = literal.world_matrix("t1_l1_east_1")
    assert literal.end_effector_pose("mpos_t1_1", block).position == pytest.approx((-0.65, 0, 0.05))


def test_eq_4_46_order_matters_once_the_robot_is_rotated(grounding):
    # Block on slot 1 North, robot at position 2: both frames are rotated in t1.
    t_block = grounding.tower_slot(1, "north", 1)
    t_robot = grounding.tower_robot_position(2)
    ours = grounding.end_effector_pose("mpos_t1_2", grounding.world_matrix("t1_l1_north_1"))
    independent = inverse(t_robot) @ t_block  # the block expressed in the robot frame
    thesis_order = t_block @ inverse(t_robot)  # eq. 4.46 as printed
    assert ours.position == pytest.approx(tuple(independent[:3, 3]))
    assert ours.position == pytest.approx((0.65, 0.0, 0.05))
    assert not np.allclose(thesis_order[:3, 3], independent[:3, 3])


@pytest.mark.parametrize("position, direction, slot", [(1, 1, 1), (2, 2, 1), (3, 1, 2), (4, 2, 2)])
def test_the_planners_rule_puts_each_slot_straight_ahead(grounding, position, direction, slot):
    # The placement rule of thesis 6.1 assumes position i faces (direction, slot): it does.
    block = grounding.world_matrix(grounding.tower_slot_frame(1, direction, slot))
    pose = grounding.end_effector_pose(f"mpos_t1_{position}", block)
    assert pose.position == pytest.approx((0.65, 0.0, 0.05), abs=1e-9)
    assert pose.quaternion == pytest.approx((1.0, 0.0, 0.0, 0.0), abs=1e-9)


def test_gripper_points_down_and_turns_with_the_block(grounding):
    block = grounding.world_matrix("t1_l2_north_1")  # along the robot's reach from position 1
    pose = grounding.end_effector_pose("mpos_t1_1", block)
    tool_z = pose.matrix[:3, 2]
    tool_x = pose.matrix[:3, 0]
    assert tool_z == pytest.approx((0, 0, -1), abs=1e-9)
    block_across = (inverse(grounding.world_matrix("mpos_t1_1")) @ block)[:3, 0]
    assert abs(float(np.dot(tool_x, block_across))) == pytest.approx(1.0)
    assert pose.z == pytest.approx(0.15)  # level 2


@pytest.mark.parametrize("level", [1, 2, 3, 4])
def test_levels_stack_by_block_height(grounding, level):
    for direction in ("east", "north"):
        assert grounding.tower_slot(level, direction, 1)[2, 3] == pytest.approx(0.1 * level - 0.05)


def test_directions_turn_by_a_quarter(grounding):
    east, north = grounding.tower_slot(1, 1, 2), grounding.tower_slot(1, 2, 2)
    assert east[:3, 3] == pytest.approx((-0.25, 0, 0.05))
    assert north[:3, 3] == pytest.approx((0, -0.25, 0.05))
    assert math.atan2(north[1, 0], north[0, 0]) == pytest.approx(math.pi / 2)


def test_jenga_tower_has_three_slots_per_level():
    jenga = _world(blocks_per_level="3", robot_positions="6")
    offsets = [jenga.tower_slot(1, "east", n)[0, 3] for n in (1, 2, 3)]
    assert offsets == pytest.approx([0.25, 0.0, -0.25])
    assert "t1_l4_north_3" in jenga.frames
    with pytest.raises(GroundingError, match="slot 4 does not exist"):
        jenga.tower_slot(1, "east", 4)


def test_robot_positions_any_number():
    six = _world(robot_positions="6")
    for n in range(1, 7):
        local = six.tower_robot_position(n)
        angle = 2 * math.pi * (n - 1) / 6
        assert local[:2, 3] == pytest.approx((0.9 * math.cos(angle), 0.9 * math.sin(angle)))
        # facing the tower: the centre lies straight ahead
        assert (inverse(local) @ [0, 0, 0, 1])[:3] == pytest.approx((0.9, 0, 0), abs=1e-9)


def test_heap_positions_face_their_block(grounding):
    for block in "abcde":
        for i in (1, 2):
            pose = grounding.end_effector_pose(
                f"mpos_{block}_{i}",
                grounding.world_matrix(grounding.resolve(f"block({block},heap,0,0)")),
            )
            assert pose.position == pytest.approx((0.8, 0.0, 0.05), abs=1e-9)


def test_every_frame_reaches_the_world_as_a_rigid_transform(grounding):
    for frame, (parent, local) in grounding.frames.items():
        world = grounding.world_matrix(frame)
        rotation = world[:3, :3]
        assert rotation @ rotation.T == pytest.approx(np.eye(3), abs=1e-9), frame
        assert np.linalg.det(rotation) == pytest.approx(1.0, abs=1e-9), frame
        assert list(world[3]) == [0.0, 0.0, 0.0, 1.0], frame
        # A frame's world pose is its parent's world pose times its local transform.
        above = np.eye(4) if parent == grounding.world.frame else grounding.world_matrix(parent)
        assert world == pytest.approx(above @ local, abs=1e-12), frame


def test_unknown_atoms_are_named(grounding):
    with pytest.raises(GroundingError, match="unknown tower 't2'"):
        grounding.resolve("tpos(t2,1,east,1)")
    with pytest.raises(GroundingError, match="names no position"):
        grounding.resolve("position(tower,n,9)")
    with pytest.raises(GroundingError, match="neither a frame"):
        grounding.resolve("nonsense((")
    with pytest.raises(GroundingError, match="unknown direction"):
        grounding.resolve("tpos(t1,1,west,1)")
