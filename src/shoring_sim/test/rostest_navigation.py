#!/usr/bin/python3
"""move_base drives the simulated robot to a goal 5 m away on the Willow map."""

import math
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import Odometry

GOAL_XY = (8.0, 5.75)
TIMEOUT_S = 150.0


class NavigationTest(unittest.TestCase):
    def test_move_base_reaches_the_goal(self):
        start = rospy.wait_for_message("sim/ground_truth", Odometry, 60.0).pose.pose.position
        self.assertAlmostEqual(math.hypot(GOAL_XY[0] - start.x, GOAL_XY[1] - start.y), 5.0, 2)
        client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(60.0)))
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = "map"
        goal.target_pose.header.stamp = rospy.Time.now()
        goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = GOAL_XY
        goal.target_pose.pose.orientation.w = 1.0
        client.send_goal(goal)
        self.assertTrue(client.wait_for_result(rospy.Duration(TIMEOUT_S)), "no result in time")
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED, client.get_goal_status_text())
        truth = rospy.wait_for_message("sim/ground_truth", Odometry, 10.0).pose.pose.position
        miss = math.hypot(truth.x - GOAL_XY[0], truth.y - GOAL_XY[1])
        self.assertLess(miss, 0.2, f"the robot stopped {miss:.2f} m from the goal")


if __name__ == "__main__":
    rospy.init_node("rostest_navigation")
    rostest.rosrun("shoring_sim", "sim_move_base_drives_5_m", NavigationTest)
