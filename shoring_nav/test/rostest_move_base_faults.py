#!/usr/bin/python3
"""move_base refuses goals that are no poses and gives up, with the reason, on unreachable ones."""

import math
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_services import map_and_make_plan
from shoring_common.ros.action_client import wait_for_result

NAN, INF = math.nan, math.inf
# Plannings (the first and one after each of the four recoveries) and rotations that can end.
PLANNINGS, ROTATIONS = 5, 2
MARGIN_S = 30.0  # a loaded machine; the bound says "it ends", not how fast


def pose(x, y, q=(0.0, 0.0, 0.0, 1.0)):
    p = PoseStamped()
    p.header.frame_id = "map"
    p.pose.position.x, p.pose.position.y = x, y
    (p.pose.orientation.x, p.pose.orientation.y, p.pose.orientation.z, p.pose.orientation.w) = q
    return p


class MoveBaseFaults(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_move_base_faults")
        cls.map, cls.make_plan = map_and_make_plan(
            lambda make_plan: make_plan(pose(1.5, 2.5), pose(3.0, 2.5), 0.0).plan, 60.0
        )
        cls.client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        assert cls.client.wait_for_server(rospy.Duration(30)), "no move_base action"
        cls.patience_s = rospy.get_param("~planner_patience_s")
        cls.recovery_limit_s = rospy.get_param("~recovery_time_limit_s")

    @classmethod
    def plan_to(cls, goal, tolerance=0.0):
        return cls.make_plan(pose(1.5, 2.5), goal, tolerance).plan

    def run_goal(self, target, timeout_s):
        self.client.send_goal(MoveBaseGoal(target_pose=target))
        start = rospy.get_time()
        # not SimpleActionClient.wait_for_result: it can miss a result that comes at once
        ended = wait_for_result(self.client, timeout_s)
        return ended, rospy.get_time() - start

    def test_non_finite_goals_are_aborted_at_once_naming_the_field(self):
        cases = [
            (pose(3.0, 2.5, (0.0, 0.0, NAN, 1.0)), "target_pose.pose.orientation"),
            (pose(3.0, 2.5, (0.0, 0.0, 0.0, INF)), "target_pose.pose.orientation"),
            (pose(3.0, 2.5, (0.0, 0.0, 0.0, 0.0)), "not a unit quaternion"),
            (pose(NAN, 2.5), "target_pose.pose.position"),
            (pose(3.0, -INF), "target_pose.pose.position"),
        ]
        for target, fragment in cases:
            ended, _ = self.run_goal(target, 10.0)
            self.assertTrue(ended, f"{fragment}: still active after 10 s")
            self.assertIn(self.client.get_state(), (GoalStatus.ABORTED, GoalStatus.REJECTED))
            self.assertIn(fragment, self.client.get_goal_status_text())

    def test_make_plan_refuses_non_finite_numbers_with_an_error(self):
        cases = [
            (pose(1.5, 2.5), pose(3.0, 2.5, (NAN, 0.0, 0.0, 1.0)), 0.0, "goal.pose.orientation"),
            (pose(1.5, 2.5), pose(INF, 2.5), 0.0, "goal.pose.position"),
            (pose(NAN, 2.5), pose(3.0, 2.5), 0.0, "start.pose.position"),
            (pose(1.5, 2.5), pose(3.0, 2.5), NAN, "tolerance"),
        ]
        for start, goal, tolerance, fragment in cases:
            with self.assertRaises(rospy.ServiceException) as raised:
                plan = self.make_plan(start, goal, tolerance).plan
                # never a plan of NaN poses
                self.fail(f"{fragment}: a plan of {len(plan.poses)} poses instead of an error")
            self.assertIn(fragment, str(raised.exception))
        # The node answers on after the errors; a tolerance far wider than the map finds the
        # free cell nearest to a goal in the wall.
        wx, wy = self.wall_cell()
        self.assertFalse(self.plan_to(pose(wx, wy)).poses)
        near = self.plan_to(pose(wx, wy), tolerance=1e30).poses  # float32 on the wire
        self.assertTrue(near)
        end = near[-1].pose.position
        self.assertLess(math.hypot(end.x - wx, end.y - wy), 1.5)
        for p in near:
            q = p.pose.orientation
            self.assertTrue(all(math.isfinite(v) for v in (p.pose.position.x, q.z, q.w)))

    def unreachable_bound_s(self):
        return PLANNINGS * self.patience_s + ROTATIONS * self.recovery_limit_s + MARGIN_S

    def wall_cell(self):
        info = self.map.info
        for i, value in enumerate(self.map.data):
            x, y = i % info.width, i // info.width
            if value == 100 and 10 < y < info.height - 10:
                return (
                    info.origin.position.x + (x + 0.5) * info.resolution,
                    info.origin.position.y + (y + 0.5) * info.resolution,
                )
        self.fail("no wall in the room map")

    def test_goal_in_a_wall_is_aborted_with_the_reason(self):
        wx, wy = self.wall_cell()
        ended, seconds = self.run_goal(pose(wx, wy), self.unreachable_bound_s())
        self.assertTrue(ended, f"goal in the wall still active after {seconds:.0f} s")
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        text = self.client.get_goal_status_text()
        self.assertIn("aborted after all recovery behaviours", text)
        self.assertIn("is in an obstacle", text)

    def test_goal_outside_the_map_is_aborted_with_the_reason(self):
        ended, seconds = self.run_goal(pose(50.0, 2.5), self.unreachable_bound_s())
        self.assertTrue(ended, f"goal outside the map still active after {seconds:.0f} s")
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        text = self.client.get_goal_status_text()
        self.assertIn("aborted after all recovery behaviours", text)
        self.assertIn("outside the costmap", text)


if __name__ == "__main__":
    rostest.rosrun("shoring_nav", "move_base_refuses_and_gives_up", MoveBaseFaults)
