#!/usr/bin/python3
"""rostest of gripper_driver with the simulated WSG gripper."""

import unittest

import rospy
import rostest
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

NODE = "/gripper_driver"


class GripperDriverTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_gripper_driver")
        for name in ("open", "close", "grasp", "sim/insert_part", "sim/remove_part"):
            rospy.wait_for_service(NODE + "/" + name, 30)

    def call(self, name):
        return rospy.ServiceProxy(NODE + "/" + name, Trigger)()

    def width_m(self):
        rospy.sleep(0.3)  # a poll after the motion
        msg = rospy.wait_for_message("/joint_states", JointState, 5)
        # The URDF's two fingers, each half the opening.
        self.assertEqual(msg.name, ["gripper_finger_left_joint", "gripper_finger_right_joint"])
        self.assertEqual(msg.position[0], msg.position[1])
        return msg.position[0] + msg.position[1], msg.effort[0]

    def test_1_open_and_close_without_a_part(self):
        res = self.call("open")
        self.assertTrue(res.success, res.message)
        self.assertAlmostEqual(self.width_m()[0], 0.110, delta=1e-4)
        res = self.call("close")
        self.assertTrue(res.success, res.message)
        self.assertIn("no part found", res.message)
        self.assertAlmostEqual(self.width_m()[0], 0.050, delta=1e-4)

    def test_2_close_on_a_block_stops_at_the_force_limit(self):
        self.assertTrue(self.call("open").success)
        self.call("sim/insert_part")
        res = self.call("close")
        self.assertTrue(res.success, res.message)
        self.assertIn("holding", res.message)
        width, force = self.width_m()
        self.assertAlmostEqual(width, 0.080, delta=1e-4)
        self.assertAlmostEqual(force, 60.0, delta=1e-3)
        self.assertTrue(self.call("open").success)
        self.call("sim/remove_part")

    def test_3_grasp_without_a_part_fails_with_the_reason(self):
        self.assertTrue(self.call("open").success)
        res = self.call("grasp")
        self.assertFalse(res.success)
        self.assertIn("no part", res.message)


if __name__ == "__main__":
    rostest.rosrun("shoring_can_driver", "gripper_driver_opens_closes_grasps", GripperDriverTest)
