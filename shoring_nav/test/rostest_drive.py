#!/usr/bin/python3
"""move_base drives the simulator around a crate that only the laser sees."""

import math
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry, Path
from std_msgs.msg import Bool

CRATE = (4.5, 2.5, 0.3, 0.7)  # centre x, y and half sizes (diff_drive_sim ~boxes)
GOAL = (7.5, 2.5, 0.0)


class DriveAroundCrate(unittest.TestCase):
    def setUp(self):
        rospy.init_node("rostest_drive")
        self.poses = []
        self.collisions = 0
        self.plans = []
        self.current_goals = []
        rospy.Subscriber("/diff_drive_sim/ground_truth", Odometry, self.on_pose)
        rospy.Subscriber("/diff_drive_sim/in_collision", Bool, self.on_collision)
        # Where global_planner publishes its plan, and move_base its goal.
        rospy.Subscriber("/move_base/GlobalPlanner/plan", Path, self.plans.append)
        rospy.Subscriber("/move_base/current_goal", PoseStamped, self.current_goals.append)
        self.client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        self.assertTrue(self.client.wait_for_server(rospy.Duration(30)), "no move_base action")

    def on_pose(self, msg):
        self.poses.append((msg.pose.pose.position.x, msg.pose.pose.position.y))

    def on_collision(self, msg):
        self.collisions += int(msg.data)

    def test_reaches_goal_around_crate(self):
        rospy.sleep(2.0)  # let the costmaps see a few scans
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = "map"
        goal.target_pose.header.stamp = rospy.Time.now()
        goal.target_pose.pose.position.x = GOAL[0]
        goal.target_pose.pose.position.y = GOAL[1]
        goal.target_pose.pose.orientation.w = 1.0
        self.client.send_goal(goal)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(150)), "no result in 150 s")
        self.assertEqual(
            self.client.get_state(), GoalStatus.SUCCEEDED, self.client.get_goal_status_text()
        )
        rospy.sleep(0.5)
        x, y = self.poses[-1]
        self.assertLess(math.hypot(x - GOAL[0], y - GOAL[1]), 0.2)
        self.assertEqual(self.collisions, 0, "the robot touched something")
        # It went around the crate: passing x = 4.5 it was clear of the crate's side.
        passing = [py for px, py in self.poses if abs(px - CRATE[0]) < 0.1]
        self.assertTrue(passing, "never passed the crate")
        self.assertTrue(all(abs(py - CRATE[1]) > CRATE[3] + 0.25 for py in passing), passing)
        # move_base/current_goal carried the goal in the map frame.
        self.assertTrue(self.current_goals, "nothing on /move_base/current_goal")
        current = self.current_goals[-1]
        self.assertEqual(current.header.frame_id, "map")
        self.assertAlmostEqual(current.pose.position.x, GOAL[0], places=6)
        self.assertAlmostEqual(current.pose.position.y, GOAL[1], places=6)
        # The last global plan avoids the crate (the global costmap marked it from the laser).
        self.assertTrue(self.plans)
        # ... and has one pose per cell of the global costmap (the room map's 0.05 m).
        plan = self.plans[-1].poses
        self.assertEqual(self.plans[-1].header.frame_id, "map")
        self.assertGreater(len(plan), 40)
        for a, b in zip(plan, plan[1:]):
            step = max(
                abs(b.pose.position.x - a.pose.position.x),
                abs(b.pose.position.y - a.pose.position.y),
            )
            self.assertLessEqual(step, 0.05 + 1e-6)
        for p in self.plans[-1].poses:
            px, py = p.pose.position.x, p.pose.position.y
            self.assertFalse(
                abs(px - CRATE[0]) < CRATE[2] and abs(py - CRATE[1]) < CRATE[3],
                "plan goes through the crate",
            )


if __name__ == "__main__":
    rostest.rosrun("shoring_nav", "move_base_drives_around_a_crate", DriveAroundCrate)
