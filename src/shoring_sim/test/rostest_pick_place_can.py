#!/usr/bin/python3
"""drivers:=can: pick block a and put it on block b through the CAN drivers."""

import unittest

import numpy as np
import rospy
import rostest
from arm_poses import tool_down
from geometry_msgs.msg import Point, Pose
from sensor_msgs.msg import JointState
from sim_client import BLOCK_HEIGHT_M, TIMEOUT_S, SimClient, block_positions

from shoring_msgs.msg import BlockStates


class PickPlaceCanTest(SimClient, unittest.TestCase):
    def test_pick_and_place_one_block(self):
        rospy.sleep(2.0)  # the drivers boot their chains (BootRetry)
        self.assertTrue(self.call("open").success)
        a0 = block_positions()["a"]
        here = self.in_base(a0)
        grasp_at = (here[0], here[1], a0[2])
        above = (here[0], here[1], 0.25)
        result = self.execute(self.goal([tool_down(*above)], 4.0))
        self.assertEqual(result.error_code, 0, result.error_string)
        result = self.execute(self.line(above, grasp_at, 3.0))
        self.assertEqual(result.error_code, 0, result.error_string)
        response = self.call("grasp")  # the simulated gripper was told about the block
        self.assertTrue(response.success, response.message)
        self.assertIn("holding a part", response.message)
        # gripper_driver publishes the new width only after its grasp command returned (its
        # poll skips while a command runs); Bullet's fingers follow that joint state, so lift
        # only once the fingers are closed on the block (half its 0.10 m width, 2 mm play).
        deadline = rospy.Time.now() + rospy.Duration(TIMEOUT_S)
        while rospy.Time.now() < deadline:
            js = rospy.wait_for_message("joint_states", JointState, TIMEOUT_S)
            if "gripper_finger_left_joint" in js.name:
                if js.position[js.name.index("gripper_finger_left_joint")] <= 0.052:
                    break
        else:
            self.fail("the fingers never closed on the block in joint_states")
        rospy.sleep(0.5)  # Bullet's fingers reach the drivers' width and press the block
        high = 0.35
        result = self.execute(self.line(grasp_at, (here[0], here[1], high), 2.0, steps=5))
        self.assertEqual(result.error_code, 0, result.error_string)
        self.assertAlmostEqual(block_positions()["a"][2] - a0[2], high - a0[2], delta=0.01)
        b = block_positions()["b"]
        on_b = self.in_base(b + np.array([0.0, 0.0, BLOCK_HEIGHT_M + 0.001]))
        result = self.execute(self.line((here[0], here[1], high), (on_b[0], on_b[1], high), 4.0))
        self.assertEqual(result.error_code, 0, result.error_string)
        result = self.execute(self.line((on_b[0], on_b[1], high), on_b, 3.0))
        self.assertEqual(result.error_code, 0, result.error_string)
        self.assertTrue(self.call("open").success)
        result = self.execute(self.line(on_b, (on_b[0], on_b[1], high), 2.0, steps=5))
        self.assertEqual(result.error_code, 0, result.error_string)
        blocks = rospy.wait_for_message("sim/blocks", BlockStates, TIMEOUT_S)
        b_pose = blocks.poses[blocks.names.index("b")]
        on_top = Pose(Point(b[0], b[1], b[2] + BLOCK_HEIGHT_M), b_pose.orientation)
        response = self.check_tower(names=["a"], expected_poses=[on_top])
        self.assertTrue(response.ok, response.message)  # within 2 cm and 3 degrees


if __name__ == "__main__":
    rospy.init_node("rostest_pick_place_can")
    rostest.rosrun("shoring_sim", "sim_pick_place_through_the_can_drivers", PickPlaceCanTest)
