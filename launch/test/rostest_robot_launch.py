#!/usr/bin/python3
"""rostest: robot.launch over simulated devices. Topics at their rates, the tf chain, one
FollowJointTrajectory goal and one move_base goal completing, and check_robot's table."""

import math
import subprocess
import threading
import time
import unittest

import actionlib
import rospy
import rostest
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState, LaserScan
from shoring_common.polling import wait_until
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectoryPoint

from shoring_msgs.msg import FollowJointTrajectoryAction, FollowJointTrajectoryGoal

TIMEOUT_S = 180.0
ARM = [f"arm_{i}_joint" for i in range(1, 7)]


class RobotLaunchTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_robot_launch")
        cls.lock = threading.Lock()
        cls.arrivals = {"joint_states": [], "odom": [], "scan": []}
        cls.joint_names = set()
        cls.positions = {}
        cls.odom = None
        rospy.Subscriber("joint_states", JointState, cls._on_joints, queue_size=200)
        rospy.Subscriber("odom", Odometry, cls._on_odom, queue_size=200)
        rospy.Subscriber("scan", LaserScan, cls._on_scan, queue_size=50)
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)

    @classmethod
    def _on_joints(cls, msg):
        with cls.lock:
            cls.arrivals["joint_states"].append(time.monotonic())
            cls.joint_names.update(msg.name)
            cls.positions.update(zip(msg.name, msg.position))

    @classmethod
    def _on_odom(cls, msg):
        with cls.lock:
            cls.arrivals["odom"].append(time.monotonic())
            cls.odom = msg

    @classmethod
    def _on_scan(cls, msg):
        with cls.lock:
            cls.arrivals["scan"].append(time.monotonic())
            cls.last_scan = msg

    def wait_for(self, condition, what, timeout_s=TIMEOUT_S):
        if not wait_until(condition, timeout_s, 0.1, lock=self.lock, stop=rospy.is_shutdown):
            self.fail(f"timed out after {timeout_s} s waiting for {what}")

    def rate_hz(self, topic, window_s=3.0):
        """Messages per second over window_s from now on (wall time)."""
        with self.lock:
            start = len(self.arrivals[topic])
        time.sleep(window_s)
        with self.lock:
            stamps = self.arrivals[topic][start:]
        return len(stamps) / window_s

    def test_1_topics_at_their_rates(self):
        self.wait_for(lambda: set(ARM) <= self.joint_names, "the arm's joint states")
        self.wait_for(
            lambda: {"gripper_finger_left_joint", "wheel_front_left_joint"} <= self.joint_names,
            "the gripper's and wheels' joint states",
        )
        self.wait_for(lambda: self.odom is not None, "odom")
        self.wait_for(lambda: len(self.arrivals["scan"]) > 0, "scan")
        # nominal: arm 20 Hz (SYNC 50 ms) + gripper 10 Hz + base 50 Hz; odom 50 Hz; scan 25 Hz.
        # Generous bands: six engineers share two cores.
        self.assertGreater(self.rate_hz("joint_states"), 0.4 * 80.0)
        self.assertGreater(self.rate_hz("odom"), 0.4 * 50.0)
        scan_rate = self.rate_hz("scan")
        self.assertGreater(scan_rate, 0.4 * 25.0)
        self.assertLess(scan_rate, 1.6 * 25.0)
        with self.lock:
            scan = self.last_scan
        self.assertEqual(scan.header.frame_id, "laser_link")
        self.assertEqual(len(scan.ranges), 541)
        self.assertTrue(all(math.isinf(r) for r in scan.ranges))  # no return anywhere: +inf

    def test_2_tf_chain(self):
        for parent, child in (
            ("map", "odom"),
            ("odom", "base_link"),
            ("map", "base_link"),
            ("base_link", "laser_link"),
        ):
            self.tf_buffer.lookup_transform(parent, child, rospy.Time(0), rospy.Duration(TIMEOUT_S))

    def test_3_follow_joint_trajectory(self):
        client = actionlib.SimpleActionClient(
            "arm_driver/follow_joint_trajectory", FollowJointTrajectoryAction
        )
        self.assertTrue(
            client.wait_for_server(rospy.Duration(TIMEOUT_S)), "no arm_driver action server"
        )
        self.wait_for(lambda: set(ARM) <= set(self.positions), "arm positions")
        with self.lock:
            start = [self.positions[j] for j in ARM]
        goal = FollowJointTrajectoryGoal()
        goal.trajectory.joint_names = ARM
        target = [p + 0.1 for p in start]
        goal.trajectory.points = [
            JointTrajectoryPoint(positions=target, time_from_start=rospy.Duration(2.0))
        ]
        client.send_goal(goal)
        self.assertTrue(client.wait_for_result(rospy.Duration(TIMEOUT_S)), "no result")
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED, client.get_goal_status_text())
        self.assertEqual(client.get_result().error_code, 0, client.get_result().error_string)
        with self.lock:
            reached = [self.positions[j] for j in ARM]
        for j, (r, t) in enumerate(zip(reached, target)):
            self.assertAlmostEqual(r, t, delta=0.02, msg=ARM[j])

    def test_4_move_base_goal(self):
        client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(TIMEOUT_S)), "no move_base")
        start = self.tf_buffer.lookup_transform(
            "map", "base_link", rospy.Time(0), rospy.Duration(TIMEOUT_S)
        )
        q = start.transform.rotation
        yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = "map"
        goal.target_pose.header.stamp = rospy.Time.now()
        goal.target_pose.pose.position.x = start.transform.translation.x + 0.8 * math.cos(yaw)
        goal.target_pose.pose.position.y = start.transform.translation.y + 0.8 * math.sin(yaw)
        goal.target_pose.pose.orientation = q
        client.send_goal(goal)
        self.assertTrue(
            client.wait_for_result(rospy.Duration(TIMEOUT_S)), "move_base did not finish"
        )
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED, client.get_goal_status_text())
        end = self.tf_buffer.lookup_transform(
            "map", "base_link", rospy.Time(0), rospy.Duration(10.0)
        )
        moved = math.hypot(
            end.transform.translation.x - start.transform.translation.x,
            end.transform.translation.y - start.transform.translation.y,
        )
        self.assertGreater(moved, 0.6)

    def test_5_check_robot(self):
        # gripper_driver homes once on start; when the simulated gripper came up after it, the
        # homing failed (check_robot shows it): home again, as an operator would. A gripper
        # query lost under load also shows as an error until the next command: up to 3 tries.
        rospy.wait_for_service("gripper_driver/home", TIMEOUT_S)
        home = rospy.ServiceProxy("gripper_driver/home", Trigger)
        runs = []
        for _ in range(3):
            home()
            run = subprocess.run(
                ["rosrun", "shoring_bringup", "check_robot", "--timeout-s", "4"],
                capture_output=True,
                text=True,
                timeout=120,
            )
            runs.append(run.stdout + run.stderr)
            for device in [*ARM, "left_wheels", "right_wheels", "gripper", "laser"]:
                self.assertIn(device, run.stdout)
            for node_id in range(1, 9):
                self.assertIn(f"node {node_id}", run.stdout)
            if run.returncode == 0:
                break
        self.assertEqual(run.returncode, 0, "\n".join(runs))
        self.assertIn("all 10 devices answer without an error", run.stdout)
        # a device that does not answer: exit 1 and its row says so
        missing = subprocess.run(
            [
                "rosrun",
                "shoring_bringup",
                "check_robot",
                "--timeout-s",
                "3",
                "--laser-node",
                "/no_laser",
            ],
            capture_output=True,
            text=True,
            timeout=120,
        )
        self.assertEqual(missing.returncode, 1, missing.stdout + missing.stderr)
        self.assertIn("not answering: laser", missing.stdout)
        laser_row = [line for line in missing.stdout.splitlines() if line.startswith("laser")]
        self.assertEqual(len(laser_row), 1, missing.stdout)
        self.assertIn("no diagnostics from /no_laser", laser_row[0])


if __name__ == "__main__":
    rostest.rosrun("shoring_bringup", "robot_launch", RobotLaunchTest)
