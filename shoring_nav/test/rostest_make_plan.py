#!/usr/bin/python3
"""move_base's ~make_plan on the Willow map: a path between free poses, none into a wall."""

import math
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalID, GoalStatus, GoalStatusArray
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from nav_services import map_and_make_plan
from std_srvs.srv import Empty
from visualization_msgs.msg import Marker, MarkerArray


def pose(x, y, yaw):
    p = PoseStamped()
    p.header.frame_id = "map"
    p.pose.position.x = x
    p.pose.position.y = y
    p.pose.orientation.z = math.sin(yaw / 2)
    p.pose.orientation.w = math.cos(yaw / 2)
    return p


def yaw_of(p):
    q = p.pose.orientation
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


class MakePlanWillow(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_make_plan")
        # move_base subscribes to the latched map; wait until it answers with a plan.
        cls.map, cls.make_plan = map_and_make_plan(
            lambda make_plan: make_plan(pose(10, 10, 0), pose(20, 30, 0), 0.0).plan
        )

    @classmethod
    def plan(cls, sx, sy, syaw, gx, gy, gyaw, tolerance=0.0):
        return cls.make_plan(pose(sx, sy, syaw), pose(gx, gy, gyaw), tolerance).plan

    def cell(self, x, y):
        info = self.map.info
        mx = int((x - info.origin.position.x) / info.resolution)
        my = int((y - info.origin.position.y) / info.resolution)
        return self.map.data[my * info.width + mx]

    def test_map_server_serves_willow(self):
        self.assertEqual((self.map.info.width, self.map.info.height), (540, 587))
        self.assertAlmostEqual(self.map.info.resolution, 0.1, places=6)
        latched = rospy.wait_for_message("/map", type(self.map), timeout=10)
        self.assertEqual(latched.info.width, 540)

    def test_plan_across_the_building(self):
        path = self.plan(10, 10, 0, 40, 45, 1.57)
        self.assertIsInstance(path, Path)
        self.assertGreater(len(path.poses), 5)
        self.assertEqual(path.header.frame_id, "map")
        first, last = path.poses[0].pose.position, path.poses[-1].pose.position
        self.assertAlmostEqual(first.x, 10, places=3)
        self.assertAlmostEqual(first.y, 10, places=3)
        self.assertAlmostEqual(last.x, 40, places=3)
        self.assertAlmostEqual(last.y, 45, places=3)
        self.assertAlmostEqual(yaw_of(path.poses[-1]), 1.57, places=3)
        length = 0.0
        for a, b in zip(path.poses, path.poses[1:]):
            pa, pb = a.pose.position, b.pose.position
            length += math.hypot(pb.x - pa.x, pb.y - pa.y)
            # every segment runs through free map cells
            steps = max(1, int(math.hypot(pb.x - pa.x, pb.y - pa.y) / 0.05))
            for k in range(steps + 1):
                t = k / steps
                value = self.cell(pa.x + t * (pb.x - pa.x), pa.y + t * (pb.y - pa.y))
                self.assertNotEqual(
                    value, 100, f"segment crosses a wall near {pa.x:.2f}, {pa.y:.2f}"
                )
        self.assertGreater(length, math.hypot(30, 35))
        self.assertLess(length, 1.5 * math.hypot(30, 35))
        # As navfn: one pose per cell of the costmap (the map's 0.1 m), not one per corner.
        for a, b in zip(path.poses, path.poses[1:]):
            pa, pb = a.pose.position, b.pose.position
            self.assertLessEqual(max(abs(pb.x - pa.x), abs(pb.y - pa.y)), 0.1 + 1e-6)
        self.assertGreater(len(path.poses), 0.7 * length / 0.1)

    def test_plan_is_published_where_rviz_users_look(self):
        plans = []
        rospy.Subscriber("/move_base/GlobalPlanner/plan", Path, plans.append)
        rospy.sleep(1.0)
        made = self.plan(10, 10, 0, 20, 30, 0)
        deadline = rospy.Time.now() + rospy.Duration(10)
        while rospy.Time.now() < deadline and not any(
            len(p.poses) == len(made.poses) and p.poses[-1].pose == made.poses[-1].pose
            for p in list(plans)
        ):
            rospy.sleep(0.1)
        self.assertTrue(plans, "nothing on /move_base/GlobalPlanner/plan")
        self.assertEqual(plans[-1].header.frame_id, "map")
        self.assertEqual(len(plans[-1].poses), len(made.poses))

    def test_no_plan_into_a_wall(self):
        info = self.map.info
        wall = next(
            i
            for i, v in enumerate(self.map.data)
            if v == 100 and 100 < i % info.width < 400 and 100 < i // info.width < 400
        )
        gx = (wall % info.width + 0.5) * info.resolution
        gy = (wall // info.width + 0.5) * info.resolution
        self.assertEqual(len(self.plan(10, 10, 0, gx, gy, 0).poses), 0)
        # ... but with a tolerance the planner stops next to it.
        near = self.plan(10, 10, 0, gx, gy, 0, tolerance=1.0)
        self.assertGreater(len(near.poses), 0)
        end = near.poses[-1].pose.position
        self.assertLessEqual(math.hypot(end.x - gx, end.y - gy), 1.0 + 1e-6)

    def test_known_object_blocks_and_unblocks_a_goal(self):
        pub = rospy.Publisher("/known_objects", MarkerArray, queue_size=1, latch=True)
        self.assertTrue(self.plan(10, 10, 0, 20, 30, 0).poses)
        box = Marker()
        box.header.frame_id = "map"
        box.ns, box.id, box.type, box.action = "block", 1, Marker.CUBE, Marker.ADD
        box.pose.position.x, box.pose.position.y = 20.0, 30.0
        box.pose.orientation.w = 1.0
        box.scale.x, box.scale.y, box.scale.z = 0.8, 0.4, 0.2
        pub.publish(MarkerArray(markers=[box]))
        deadline = rospy.Time.now() + rospy.Duration(10)
        while rospy.Time.now() < deadline and self.plan(10, 10, 0, 20, 30, 0).poses:
            rospy.sleep(0.2)
        self.assertFalse(self.plan(10, 10, 0, 20, 30, 0).poses, "the block did not block")
        # A goal 1 m beside the block is still reachable.
        self.assertTrue(self.plan(10, 10, 0, 21.0, 30, 0).poses)
        clear = Marker()
        clear.action = Marker.DELETEALL
        pub.publish(MarkerArray(markers=[clear]))
        deadline = rospy.Time.now() + rospy.Duration(10)
        while rospy.Time.now() < deadline and not self.plan(10, 10, 0, 20, 30, 0).poses:
            rospy.sleep(0.2)
        self.assertTrue(self.plan(10, 10, 0, 20, 30, 0).poses, "the block was not removed")

    def test_clear_costmaps_service(self):
        rospy.wait_for_service("/move_base/clear_costmaps", timeout=10)
        rospy.ServiceProxy("/move_base/clear_costmaps", Empty)()
        self.assertTrue(self.plan(10, 10, 0, 20, 30, 0).poses)

    def test_simple_goal_starts_the_action(self):
        statuses = []
        rospy.Subscriber("/move_base/status", GoalStatusArray, statuses.append)
        pub = rospy.Publisher("/move_base_simple/goal", PoseStamped, queue_size=1, latch=True)
        rospy.sleep(1.0)
        pub.publish(pose(20, 30, 0))
        deadline = rospy.Time.now() + rospy.Duration(10)
        active = False
        while rospy.Time.now() < deadline and not active:
            rospy.sleep(0.2)
            active = any(
                s.status == GoalStatus.ACTIVE for msg in list(statuses) for s in msg.status_list
            )
        self.assertTrue(active, "move_base_simple/goal did not start a move_base goal")
        rospy.Publisher("/move_base/cancel", GoalID, queue_size=1, latch=True).publish(GoalID())


if __name__ == "__main__":
    rostest.rosrun("shoring_nav", "move_base_make_plan_willow", MakePlanWillow)
