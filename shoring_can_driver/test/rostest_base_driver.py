#!/usr/bin/python3
"""rostest of base_driver with simulated wheel drives: cmd_vel, odom, tf, timeout, halt."""

import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

NODE = "/base_driver"
LEFT = ["wheel_front_left_joint", "wheel_middle_left_joint", "wheel_rear_left_joint"]
RIGHT = ["wheel_front_right_joint", "wheel_middle_right_joint", "wheel_rear_right_joint"]


class BaseDriverTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_base_driver")
        cls.cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=10)
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        rospy.wait_for_service(NODE + "/recover", 30)
        rospy.wait_for_message("/odom", Odometry, 30)

    def drive(self, linear, angular, seconds):
        rate = rospy.Rate(20)
        end = rospy.Time.now() + rospy.Duration(seconds)
        twist = Twist()
        twist.linear.x = linear
        twist.angular.z = angular
        while rospy.Time.now() < end:
            self.cmd.publish(twist)
            rate.sleep()

    def odom(self):
        return rospy.wait_for_message("/odom", Odometry, 5)

    def test_1_drives_forward_and_odometry_follows(self):
        start = self.odom().pose.pose.position.x
        self.drive(0.25, 0.0, 2.0)
        moving = self.odom()
        self.assertAlmostEqual(moving.twist.twist.linear.x, 0.25, delta=0.02)
        self.assertAlmostEqual(moving.pose.pose.position.x - start, 0.5, delta=0.1)
        self.assertEqual(moving.header.frame_id, "odom")
        self.assertEqual(moving.child_frame_id, "base_link")
        t = self.tf_buffer.lookup_transform("odom", "base_link", rospy.Time(0), rospy.Duration(2))
        self.assertAlmostEqual(t.transform.translation.x, moving.pose.pose.position.x, delta=0.05)
        # No more cmd_vel: the base stops after the command timeout.
        rospy.sleep(1.0)
        x1 = self.odom().pose.pose.position.x
        rospy.sleep(0.5)
        self.assertAlmostEqual(self.odom().pose.pose.position.x, x1, delta=1e-6)

    def wheels(self):
        msg = rospy.wait_for_message("/joint_states", JointState, 5)
        self.assertEqual(msg.name, LEFT + RIGHT)  # the URDF's wheel joints
        return dict(zip(msg.name, msg.position))

    def test_3_wheel_joints_turn_with_their_side(self):
        before = self.wheels()
        self.drive(0.0, 0.5, 1.0)  # turn left on the spot: left wheels back, right forward
        after = self.wheels()
        for name in LEFT:
            self.assertLess(after[name] - before[name], -0.1, name)
            self.assertEqual(after[name], after[LEFT[0]])
        for name in RIGHT:
            self.assertGreater(after[name] - before[name], 0.1, name)
            self.assertEqual(after[name], after[RIGHT[0]])

    def test_2_halt_ignores_cmd_vel_until_recover(self):
        halt = rospy.ServiceProxy(NODE + "/halt", Trigger)()
        self.assertTrue(halt.success, halt.message)
        x0 = self.odom().pose.pose.position.x
        self.drive(0.25, 0.0, 0.5)
        self.assertAlmostEqual(self.odom().pose.pose.position.x, x0, delta=1e-6)
        recover = rospy.ServiceProxy(NODE + "/recover", Trigger)()
        self.assertTrue(recover.success, recover.message)
        self.drive(0.25, 0.0, 0.5)
        self.assertGreater(self.odom().pose.pose.position.x - x0, 0.05)


if __name__ == "__main__":
    rostest.rosrun(
        "shoring_can_driver", "base_driver_drives_and_integrates_odometry", BaseDriverTest
    )
