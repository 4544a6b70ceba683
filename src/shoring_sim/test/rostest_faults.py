#!/usr/bin/python3
"""The faults of a scenario file, through the node's interfaces (scenario test_faults.yaml)."""

import unittest

import rospy
import rostest
from arm_poses import tool_down
from sensor_msgs.msg import LaserScan
from sim_client import TIMEOUT_S, SimClient, block_positions
from std_msgs.msg import Empty

from shoring_msgs.msg import FollowJointTrajectoryResult


class FaultsTest(SimClient, unittest.TestCase):
    def test_1_the_first_goal_aborts_as_injected(self):
        result = self.execute(self.goal([tool_down(0.8, 0.0, 0.25)], 3.0))
        self.assertEqual(result.error_code, FollowJointTrajectoryResult.PATH_TOLERANCE_VIOLATED)
        self.assertIn("injected", result.error_string)
        result = self.execute(self.goal([tool_down(0.8, 0.0, 0.25)], 3.0))  # the next one runs
        self.assertEqual(result.error_code, FollowJointTrajectoryResult.SUCCESSFUL)

    def test_2_the_block_slips_out_of_the_gripper(self):
        a0 = block_positions()["a"]
        grasp_at = (0.8, 0.0, a0[2])
        self.assertEqual(self.execute(self.line((0.8, 0.0, 0.25), grasp_at, 3.0)).error_code, 0)
        response = self.call("grasp")
        self.assertTrue(response.success, response.message)
        self.assertEqual(self.execute(self.line(grasp_at, (0.8, 0.0, 0.2), 1.5)).error_code, 0)
        self.assertGreater(block_positions()["a"][2], a0[2] + 0.1)  # lifted, not yet slipped
        rospy.sleep(4.0)  # the slip comes 4 s after the grasp
        self.assertTrue(self.settle(timeout_s=5.0).settled)
        self.assertAlmostEqual(block_positions()["a"][2], a0[2], delta=0.01)  # back on the floor

    def test_3_an_obstacle_appears_on_the_trigger(self):
        self.call("open")
        up = self.execute(self.line((0.8, 0.0, 0.2), (0.8, 0.0, 0.35), 1.0, steps=3))
        self.assertEqual(up.error_code, 0)  # out of the laser's plane: the arm is seen too
        before = rospy.wait_for_message("scan", LaserScan, TIMEOUT_S).ranges[270]
        self.assertGreater(before, 1.2)  # the room's wall, 1.37 m ahead
        trigger = rospy.Publisher("/sim_test/trigger", Empty, queue_size=1, latch=True)
        trigger.publish(Empty())
        deadline = rospy.Time.now() + rospy.Duration(TIMEOUT_S)
        ahead = before
        while rospy.Time.now() < deadline and abs(ahead - 1.0) > 0.02:
            ahead = rospy.wait_for_message("scan", LaserScan, TIMEOUT_S).ranges[270]
        self.assertAlmostEqual(ahead, 1.0, delta=0.02)


if __name__ == "__main__":
    rospy.init_node("rostest_faults")
    rostest.rosrun("shoring_sim", "sim_faults", FaultsTest)
