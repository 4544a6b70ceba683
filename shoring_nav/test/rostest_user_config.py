#!/usr/bin/python3
"""move_base started with a configuration in the tutorial's layout: read, warned, planning."""

import os
import subprocess
import tempfile
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from nav_msgs.srv import GetPlan

# The keys of test/data/user_config/ that shoring_nav does not support.
UNSUPPORTED = [
    "/move_base/global_costmap/update_frequency",
    "/move_base/local_costmap/update_frequency",
    "/move_base/global_costmap/max_obstacle_height",
    "/move_base/local_costmap/max_obstacle_height",
    "/move_base/DWAPlannerROS/max_vel_trans",
    "/move_base/NavfnROS/visualize_potential",
    "/move_base/shutdown_costmaps",
]


def pose(x, y):
    p = PoseStamped()
    p.header.frame_id = "map"
    p.pose.position.x, p.pose.position.y = x, y
    p.pose.orientation.w = 1.0
    return p


class UserConfig(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_user_config")
        cls.plans = []
        rospy.Subscriber("/move_base/NavfnROS/plan", Path, cls.plans.append)
        cls.log = tempfile.NamedTemporaryFile(mode="w+", suffix=".log", delete=False)
        cls.node = subprocess.Popen(
            # Line-buffered stdout: the INFO lines reach the file as they are printed.
            ["stdbuf", "-oL", "rosrun", "shoring_nav", "move_base", "__name:=move_base"],
            stdout=cls.log,
            stderr=subprocess.STDOUT,
        )
        rospy.wait_for_service("/move_base/make_plan", timeout=60)
        cls.make_plan = rospy.ServiceProxy("/move_base/make_plan", GetPlan)

    @classmethod
    def tearDownClass(cls):
        cls.node.terminate()
        cls.node.wait(timeout=30)
        os.unlink(cls.log.name)

    def output(self):
        with open(self.log.name) as f:
            return f.read()

    def test_every_unsupported_key_is_named(self):
        expected_info = [
            "navfn/NavfnROS, dwa_local_planner/DWAPlannerROS",
            "local costmap: frame odom, rolling window",
            "sources: laser_scan_sensor(scan)",
        ]
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline and not all(t in self.output() for t in expected_info):
            time.sleep(0.2)
        out = self.output()
        warnings = [line for line in out.splitlines() if "[ WARN]" in line]
        for key in UNSUPPORTED:
            self.assertTrue(
                any(f"move_base: {key}: " in w for w in warnings), f"no warning names {key}:\n{out}"
            )
        self.assertEqual(len(warnings), len(UNSUPPORTED), out)
        # ... and what was read is said once.
        for text in expected_info:
            self.assertIn(text, out)

    def test_plans_and_publishes_on_navfn_topic(self):
        deadline = time.monotonic() + 30
        path = self.make_plan(pose(1.0, 1.0), pose(9.0, 1.0), 0.0).plan
        while time.monotonic() < deadline and not path.poses:
            rospy.sleep(0.5)
            path = self.make_plan(pose(1.0, 1.0), pose(9.0, 1.0), 0.0).plan
        self.assertTrue(path.poses, "no plan with the tutorial's configuration")
        self.assertAlmostEqual(path.poses[-1].pose.position.x, 9.0, places=3)
        while time.monotonic() < deadline and not self.plans:
            rospy.sleep(0.1)
        self.assertTrue(self.plans, "nothing on /move_base/NavfnROS/plan")
        self.assertGreater(len(self.plans[-1].poses), 0.7 * 8.0 / 0.05)


if __name__ == "__main__":
    rostest.rosrun("shoring_nav", "move_base_user_config", UserConfig)
