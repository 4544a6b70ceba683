#!/usr/bin/python3
"""move_base started with a configuration in the tutorial's layout: read, warned, planning."""

import math
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from nav_msgs.srv import GetPlan
from rosgraph_msgs.msg import Log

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
        cls.logs = []
        rospy.init_node("rostest_user_config")
        # /rosout_agg repeats every node's log lines (the master's rosout node).
        rospy.Subscriber("/rosout_agg", Log, cls.logs.append)
        cls.plans = []
        rospy.Subscriber("/move_base/NavfnROS/plan", Path, cls.plans.append)
        rospy.wait_for_service("/move_base/make_plan", timeout=60)
        cls.make_plan = rospy.ServiceProxy("/move_base/make_plan", GetPlan)

    def plan(self):
        return self.make_plan(pose(1.0, 1.0), pose(9.0, 1.0), 0.0).plan

    def test_plans_and_publishes_on_navfn_topic(self):
        deadline = rospy.Time.now() + rospy.Duration(30)
        path = self.plan()
        while rospy.Time.now() < deadline and not path.poses:
            rospy.sleep(0.5)
            path = self.plan()
        self.assertTrue(path.poses, "no plan with the tutorial's configuration")
        self.assertAlmostEqual(path.poses[-1].pose.position.x, 9.0, places=3)
        while rospy.Time.now() < deadline and not self.plans:
            rospy.sleep(0.1)
        self.assertTrue(self.plans, "nothing on /move_base/NavfnROS/plan")
        self.assertGreater(len(self.plans[-1].poses), 0.7 * 8.0 / 0.05)

    def test_every_unsupported_key_is_named(self):
        def move_base_warnings():
            return [m.msg for m in list(self.logs) if m.name == "/move_base" and m.level == Log.WARN]

        deadline = rospy.Time.now() + rospy.Duration(30)
        while rospy.Time.now() < deadline and not all(
            any(w.startswith("move_base: " + key + ": ") for w in move_base_warnings())
            for key in UNSUPPORTED
        ):
            rospy.sleep(0.2)
        warnings = move_base_warnings()
        for key in UNSUPPORTED:
            self.assertTrue(
                any(w.startswith("move_base: " + key + ": ") for w in warnings),
                f"no warning naming {key} in {warnings}",
            )
        self.assertTrue(math.isfinite(len(warnings)))


if __name__ == "__main__":
    rostest.rosrun("shoring_nav", "move_base_user_config", UserConfig)
