#!/usr/bin/python3
"""The localization node converges to the simulator's ground truth from a wrong guess."""

import math
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseWithCovarianceStamped, Twist
from nav_msgs.msg import Odometry


class LocalizationConverges(unittest.TestCase):
    def setUp(self):
        rospy.init_node("rostest_localization")
        self.truth = None
        self.estimate = None
        rospy.Subscriber("/diff_drive_sim/ground_truth", Odometry, self.on_truth)
        rospy.Subscriber("/amcl_pose", PoseWithCovarianceStamped, self.on_estimate)
        self.cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        self.tf = tf2_ros.Buffer()
        self.listener = tf2_ros.TransformListener(self.tf)

    def on_truth(self, msg):
        self.truth = msg.pose.pose

    def on_estimate(self, msg):
        self.estimate = msg.pose.pose

    def drive(self, v, w, seconds):
        twist = Twist()
        twist.linear.x = v
        twist.angular.z = w
        end = rospy.Time.now() + rospy.Duration(seconds)
        while rospy.Time.now() < end and not rospy.is_shutdown():
            self.cmd.publish(twist)
            rospy.sleep(0.05)

    def test_converges(self):
        rospy.sleep(2.0)
        first_error = None
        for v, w, t in [(0.3, 0.0, 3.0), (0.2, 0.4, 3.0), (0.3, 0.0, 3.0), (0.2, -0.4, 3.0)]:
            self.drive(v, w, t)
            if first_error is None and self.estimate is not None and self.truth is not None:
                first_error = self.error()
        self.drive(0.0, 0.0, 1.0)
        rospy.sleep(1.0)
        self.assertIsNotNone(self.estimate, "no amcl_pose published")
        self.assertLess(self.error(), 0.2, f"estimate {self.estimate} vs truth {self.truth}")
        # map -> odom is published and, with exact odometry, close to identity.
        t = self.tf.lookup_transform("map", "odom", rospy.Time(0), rospy.Duration(2.0))
        self.assertLess(math.hypot(t.transform.translation.x, t.transform.translation.y), 0.25)

    def error(self):
        return math.hypot(
            self.estimate.position.x - self.truth.position.x,
            self.estimate.position.y - self.truth.position.y,
        )


if __name__ == "__main__":
    rostest.rosrun("shoring_nav", "localization_converges", LocalizationConverges)
