#!/usr/bin/python3
"""The simulated base and laser through their topics (scenario test_corridor.yaml)."""

import math
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan

TIMEOUT_S = 60.0


class BaseLaserTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.cmd = rospy.Publisher("cmd_vel", Twist, queue_size=10)
        cls.buffer = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.buffer)
        rospy.wait_for_message("odom", Odometry, TIMEOUT_S)

    def drive(self, speed_m_s, duration_s, stop=True):
        start = rospy.Time.now()
        msg = Twist()
        msg.linear.x = speed_m_s
        while (rospy.Time.now() - start).to_sec() < duration_s and not rospy.is_shutdown():
            self.cmd.publish(msg)
            rospy.sleep(0.05)
        if stop:
            self.cmd.publish(Twist())

    @staticmethod
    def poses():
        odom = rospy.wait_for_message("odom", Odometry, TIMEOUT_S)
        truth = rospy.wait_for_message("sim/ground_truth", Odometry, TIMEOUT_S)
        return odom, truth

    def wait_still(self):
        for _ in range(200):
            odom, _ = self.poses()
            if odom.twist.twist.linear.x == 0.0 and odom.twist.twist.angular.z == 0.0:
                return
            rospy.sleep(0.05)
        self.fail("the base did not stop")

    def test_1_box_ahead_in_the_scan(self):
        scan = rospy.wait_for_message("scan", LaserScan, TIMEOUT_S)
        self.assertEqual(scan.header.frame_id, "laser_link")
        self.assertEqual(len(scan.ranges), 541)
        self.assertAlmostEqual(scan.angle_min, -math.radians(135), places=6)
        self.assertAlmostEqual(scan.angle_increment, math.radians(0.5), places=6)
        self.assertAlmostEqual(scan.range_min, 0.05)
        self.assertAlmostEqual(scan.range_max, 20.0)
        ahead = scan.ranges[270]
        self.assertAlmostEqual(ahead, 2.0, delta=0.02, msg=f"beam straight ahead reads {ahead}")
        for k in (-8, 8):  # +-4 degrees still hit the 0.4 m box face
            expected = 2.0 / math.cos(math.radians(0.5 * k))
            self.assertAlmostEqual(scan.ranges[270 + k], expected, delta=0.02)
        for r in scan.ranges:  # REP 117: a number in range, or +inf for no return
            self.assertTrue(math.isinf(r) or scan.range_min <= r <= scan.range_max, r)

    def test_2_cmd_vel_for_2_s_drives_0_6_m(self):
        odom0, truth0 = self.poses()
        self.assertEqual(odom0.header.frame_id, "odom")
        self.assertEqual(truth0.header.frame_id, "map")
        self.drive(0.3, 2.0)
        self.wait_still()
        odom, truth = self.poses()
        d_odom = math.hypot(
            odom.pose.pose.position.x - odom0.pose.pose.position.x,
            odom.pose.pose.position.y - odom0.pose.pose.position.y,
        )
        d_truth = math.hypot(
            truth.pose.pose.position.x - truth0.pose.pose.position.x,
            truth.pose.pose.position.y - truth0.pose.pose.position.y,
        )
        self.assertAlmostEqual(d_odom, 0.6, delta=0.02)
        self.assertAlmostEqual(d_truth, 0.6, delta=0.02)
        self.assertAlmostEqual(truth.pose.pose.position.y, 5.75, delta=0.005)
        stamped = self.buffer.lookup_transform(
            "odom", "base_link", rospy.Time(0), rospy.Duration(TIMEOUT_S)
        )
        self.assertAlmostEqual(stamped.transform.translation.x, odom.pose.pose.position.x, 2)

    def test_3_command_timeout_stops_the_base(self):
        _, truth0 = self.poses()
        self.drive(0.3, 0.5, stop=False)  # then silence: base_driver stops after 0.5 s
        rospy.sleep(2.0)
        _, truth = self.poses()
        moved = truth.pose.pose.position.x - truth0.pose.pose.position.x
        # 0.5 s commanded plus at most the 0.5 s timeout: 0.15-0.3 m, never the 0.75 m of 2.5 s
        self.assertGreater(moved, 0.1)
        self.assertLess(moved, 0.35)
        self.assertEqual(truth.twist.twist.linear.x, 0.0)


if __name__ == "__main__":
    rospy.init_node("rostest_base_laser")
    rostest.rosrun("shoring_sim", "sim_base_and_laser", BaseLaserTest)
