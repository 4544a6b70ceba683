#!/usr/bin/python3
"""The dispatcher against move_base and arm_planner in the room of dispatch_room.yaml."""

import math
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from dispatcher_client import DispatcherClient, atom, heap_state
from geometry_msgs.msg import PoseStamped
from nav_msgs.srv import GetPlan
from visualization_msgs.msg import Marker, MarkerArray

from shoring_grounding.grounding import HERE
from shoring_msgs.msg import AbstractState


def map_pose(x, y):
    pose = PoseStamped()
    pose.header.frame_id = "map"
    pose.pose.position.x, pose.pose.position.y, pose.pose.orientation.w = x, y, 1.0
    return pose


class DispatcherChecks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.wait_for_service("/move_base/make_plan", timeout=60)
        make_plan = rospy.ServiceProxy("/move_base/make_plan", GetPlan)
        # move_base plans once it has the latched map
        deadline = rospy.Time.now() + rospy.Duration(30)
        while rospy.Time.now() < deadline:
            if make_plan(map_pose(2, 2), map_pose(3, 3), 0.0).plan.poses:
                break
            rospy.sleep(0.5)
        cls.dispatcher = DispatcherClient()
        # a listener on the tall dispatcher's markers, so that it need not wait for one
        cls.tall_markers = rospy.Subscriber("/tall/known_objects", MarkerArray, lambda _m: None)
        cls.tall = DispatcherClient("/tall_geometric_check")

    def check(self, state, *action, **kwargs):
        return self.dispatcher.check(state, *action, **kwargs)

    def test_move_from_heap_to_tower_is_feasible_with_its_path_length(self):
        status, result = self.check(heap_state(), "moveTo", "tower", "n", 3)
        self.assertEqual(status, GoalStatus.SUCCEEDED)
        self.assertTrue(result.feasible, result.reason)
        straight = math.hypot(11.1 - 6.8, 10.0 - 8.5)  # mpos_a_1 -> mpos_t1_3
        self.assertGreaterEqual(result.cost, straight - 0.05)
        self.assertLess(result.cost, 2 * straight)

    def test_move_into_the_pillar_is_infeasible(self):
        status, result = self.check(heap_state(), "moveTo", "heap", "c", 2)
        self.assertEqual(status, GoalStatus.SUCCEEDED)
        self.assertFalse(result.feasible)
        self.assertIn("no path from position(heap,a,1) to position(heap,c,2)", result.reason)
        # the free side of the same block is reachable
        _, result = self.check(heap_state(), "moveTo", "heap", "c", 1)
        self.assertTrue(result.feasible, result.reason)

    def test_placed_blocks_are_published_as_known_objects(self):
        state = heap_state(robot=("position", "tower", "n", 1), holding="c", on_tower=("a",))
        status, result = self.check(state, "moveTo", "heap", "b", 1)
        self.assertTrue(result.feasible, result.reason)
        markers = rospy.wait_for_message("/known_objects", MarkerArray, timeout=5).markers
        cubes = [m for m in markers if m.type == Marker.CUBE and m.action == Marker.ADD]
        self.assertEqual(len(cubes), 3)  # a on the tower, b and d on the heap; c is held
        self.assertTrue(all(m.header.frame_id == "map" for m in cubes))
        on_tower = [m for m in cubes if m.pose.position.x > 10]
        self.assertEqual(len(on_tower), 1)
        self.assertAlmostEqual(on_tower[0].pose.position.x, 12.25, places=6)  # east slot 1
        self.assertAlmostEqual(on_tower[0].pose.position.y, 10.0, places=6)
        self.assertAlmostEqual(on_tower[0].scale.y, 0.6, places=6)

    def test_put_first_from_the_matching_position_is_feasible(self):
        state = heap_state(robot=("position", "tower", "n", 1), holding="a")
        status, result = self.check(state, "putFirst", "a", 1, 1, 1)
        self.assertEqual(status, GoalStatus.SUCCEEDED)
        self.assertTrue(result.feasible, result.reason)
        self.assertGreater(result.cost, 0.0)

    def test_put_parallel_next_to_a_placed_block_is_feasible(self):
        state = heap_state(robot=("position", "tower", "n", 3), holding="b", on_tower=("a",))
        status, result = self.check(state, "putParallel", "b", "a", 1, 2, 1)
        self.assertTrue(result.feasible, result.reason)

    def test_put_first_onto_a_slot_beside_the_robot_is_infeasible(self):
        state = heap_state(robot=("position", "tower", "n", 1), holding="a")
        status, result = self.check(state, "putFirst", "a", 1, 1, 2)
        self.assertEqual(status, GoalStatus.SUCCEEDED)
        self.assertFalse(result.feasible)
        self.assertTrue(result.reason.startswith("no_ik_solution"), result.reason)

    def test_grab_from_heap_is_feasible(self):
        status, result = self.check(heap_state(), "grabFromHeap", "a")
        self.assertEqual(status, GoalStatus.SUCCEEDED)
        self.assertTrue(result.feasible, result.reason)

    def test_finish_level_needs_no_geometry(self):
        state = heap_state(robot=("position", "tower", "n", 1), on_tower=("a", "b"))
        status, result = self.check(state, "finishLevel", 1)
        self.assertEqual(status, GoalStatus.SUCCEEDED)
        self.assertTrue(result.feasible)
        self.assertEqual(result.reason, "no geometry")

    def test_a_state_without_robot_position_is_refused(self):
        status, result = self.check(heap_state(robot=None), "moveTo", "tower", "n", 1)
        self.assertEqual(status, GoalStatus.ABORTED)
        self.assertFalse(result.feasible)
        self.assertIn("no robot position", result.reason)

    def test_executing_finish_level_moves_nothing(self):
        state = heap_state(robot=("position", "tower", "n", 1), on_tower=("a", "b"))
        status, result = self.check(state, "finishLevel", 1, execute=True)
        self.assertEqual(status, GoalStatus.SUCCEEDED)
        self.assertTrue(result.feasible)
        self.assertEqual(result.reason, "no motion")

    def test_executing_a_pick_without_a_robot_names_the_arm_failure(self):
        # No joint_states and no map -> base_link here: the arm planner cannot start the pick.
        status, result = self.check(heap_state(), "grabFromHeap", "c", execute=True)
        self.assertEqual(status, GoalStatus.SUCCEEDED)
        self.assertFalse(result.feasible)
        self.assertRegex(result.reason, r"^(no_joint_states|tf_lookup_failed): ")

    def test_a_moveto_from_here_without_a_measured_pose_is_refused(self):
        state = heap_state()
        state.atoms = [a for a in state.atoms if a.name != "position"] + [atom(*HERE)]
        status, result = self.check(state, "moveTo", "tower", "n", 1)
        self.assertEqual(status, GoalStatus.ABORTED)
        self.assertIn("measured pose is not known", result.reason)

    # -- the arm at a moveTo's goal (the tall dispatcher): the block held in transport
    # reaches into a tower of six levels beside a diagonal position (the reach table's
    # start_in_collision there)

    def test_a_diagonal_position_beside_six_levels_is_rejected_with_the_block_held(self):
        status, result = self.tall.check(tall_state(6), "moveTo", "tower", "n", 2)
        self.assertEqual(status, GoalStatus.SUCCEEDED, result.reason)
        self.assertFalse(result.feasible)
        self.assertTrue(result.reason.startswith("arm_in_collision_at_goal: "), result.reason)
        self.assertIn("holding m", result.reason)
        self.assertIn("held block with block_", result.reason)
        # Executed, it is refused before the base moves (no move_base goal: none runs here).
        status, result = self.tall.check(tall_state(6), "moveTo", "tower", "n", 2, execute=True)
        self.assertEqual(status, GoalStatus.SUCCEEDED, result.reason)
        self.assertTrue(result.reason.startswith("arm_in_collision_at_goal: "), result.reason)

    def test_the_same_move_without_the_block_or_beside_a_low_tower_is_feasible(self):
        _, result = self.tall.check(tall_state(6, holding=False), "moveTo", "tower", "n", 2)
        self.assertTrue(result.feasible, result.reason)
        _, result = self.tall.check(tall_state(3), "moveTo", "tower", "n", 2)
        self.assertTrue(result.feasible, result.reason)
        # A position facing the tall tower's side: the held block stays clear of it.
        _, result = self.tall.check(tall_state(6), "moveTo", "tower", "n", 3)
        self.assertTrue(result.feasible, result.reason)


def tall_state(levels, holding=True, robot=("position", "tower", "n", 5)):
    """``levels`` full levels of the tall world's tower (directions alternating from East),
    the next block (m for six levels) in the gripper or on the heap, the rest on the heap."""
    names = "abcdefghijklmn"
    atoms = []
    for i, block in enumerate(names):
        level, slot = i // 2 + 1, i % 2 + 1
        if level <= levels:
            atoms.append(atom("block", block, "tower", level, slot))
        elif i == 2 * levels and holding:
            atoms.append(atom("block", block, "grab", 0, 0))
        else:
            atoms.append(atom("block", block, "heap", 0, 0))
    atoms += [atom("direction", level, 2 - level % 2) for level in range(1, levels + 1)]
    atoms.append(atom(*robot))
    return AbstractState(atoms=atoms)


if __name__ == "__main__":
    rospy.init_node("rostest_dispatcher")
    rostest.rosrun("shoring_grounding", "dispatcher_checks_actions", DispatcherChecks)
