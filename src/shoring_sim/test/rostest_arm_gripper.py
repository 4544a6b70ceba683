#!/usr/bin/python3
"""The simulated arm and gripper behind arm_driver's and gripper_driver's interfaces."""

import math
import os
import tempfile
import unittest

import actionlib
import numpy as np
import rospy
import rostest
from arm_poses import tool_down
from geometry_msgs.msg import Point, Pose, Quaternion
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from shoring_sim.png import decode_png
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectoryPoint

from shoring_msgs.msg import (
    BlockStates,
    FollowJointTrajectoryAction,
    FollowJointTrajectoryGoal,
    FollowJointTrajectoryResult,
)
from shoring_msgs.srv import CheckTower, Render, Settle

TIMEOUT_S = 60.0
ARM = [f"arm_{i}_joint" for i in range(1, 7)]
BLOCK_HEIGHT_M = 0.10


def joint_positions():
    msg = rospy.wait_for_message("joint_states", JointState, TIMEOUT_S)
    return dict(zip(msg.name, msg.position))


def block_positions():
    msg = rospy.wait_for_message("sim/blocks", BlockStates, TIMEOUT_S)
    return {
        n: np.array([p.position.x, p.position.y, p.position.z])
        for n, p in zip(msg.names, msg.poses)
    }


class ArmGripperTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.arm = actionlib.SimpleActionClient(
            "arm_driver/follow_joint_trajectory", FollowJointTrajectoryAction
        )
        assert cls.arm.wait_for_server(rospy.Duration(TIMEOUT_S))
        cls.gripper = {}
        for kind in ("open", "close", "grasp", "stop", "home"):
            rospy.wait_for_service(f"gripper_driver/{kind}", TIMEOUT_S)
            cls.gripper[kind] = rospy.ServiceProxy(f"gripper_driver/{kind}", Trigger)
        rospy.wait_for_service("shoring_sim/check_tower", TIMEOUT_S)
        cls.settle = rospy.ServiceProxy("shoring_sim/settle", Settle)
        cls.check_tower = rospy.ServiceProxy("shoring_sim/check_tower", CheckTower)
        cls.render = rospy.ServiceProxy("shoring_sim/render", Render)
        truth = rospy.wait_for_message("sim/ground_truth", Odometry, TIMEOUT_S).pose.pose
        q = truth.orientation
        cls.base_yaw = 2 * math.atan2(q.z, q.w)
        cls.base_xy = np.array([truth.position.x, truth.position.y])

    def in_base(self, point):
        """A map point in base_link (the base stands still in this test)."""
        c, s = math.cos(self.base_yaw), math.sin(self.base_yaw)
        d = np.asarray(point[:2]) - self.base_xy
        return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1], point[2]])

    def goal(self, waypoints, duration_s):
        goal = FollowJointTrajectoryGoal()
        goal.trajectory.joint_names = ARM
        for k, q in enumerate(waypoints, start=1):
            goal.trajectory.points.append(
                JointTrajectoryPoint(
                    positions=q, time_from_start=rospy.Duration(duration_s * k / len(waypoints))
                )
            )
        return goal

    def line(self, start, end, duration_s, steps=10):
        """A straight tool line in base_link, as joint waypoints."""
        start, end = np.asarray(start, float), np.asarray(end, float)
        points = [tool_down(*(start + (end - start) * k / steps)) for k in range(1, steps + 1)]
        return self.goal(points, duration_s)

    def execute(self, goal):
        self.arm.send_goal(goal)
        self.assertTrue(self.arm.wait_for_result(rospy.Duration(TIMEOUT_S)))
        return self.arm.get_result()

    def call(self, kind):
        return self.gripper[kind]()

    def test_1_rejects_bad_goals(self):
        goal = self.goal([[0.0] * 6], 1.0)
        goal.trajectory.joint_names = ARM[:5] + ["elbow"]
        result = self.execute(goal)
        self.assertEqual(result.error_code, FollowJointTrajectoryResult.INVALID_JOINTS)
        self.assertIn("unknown joint 'elbow'", result.error_string)
        goal = self.goal([[0.0, 3.5, 0.0, 0.0, 0.0, 0.0]], 1.0)
        result = self.execute(goal)
        self.assertEqual(result.error_code, FollowJointTrajectoryResult.INVALID_GOAL)
        self.assertIn("outside its limits", result.error_string)
        goal = self.goal([[0.0, 2.0, 0.0, 0.0, 0.0, 0.0]], 0.5)  # 4 rad/s > 1.26 rad/s
        result = self.execute(goal)
        self.assertEqual(result.error_code, FollowJointTrajectoryResult.INVALID_GOAL)
        self.assertIn("rad/s", result.error_string)

    def test_2_trajectory_ends_within_0_01_rad(self):
        target = tool_down(0.8, 0.0, 0.25)
        result = self.execute(self.goal([target], 4.0))
        self.assertEqual(
            result.error_code, FollowJointTrajectoryResult.SUCCESSFUL, result.error_string
        )
        positions = joint_positions()
        for name, q in zip(ARM, target):
            self.assertAlmostEqual(positions[name], q, delta=0.01, msg=name)
        for name in (
            "gripper_finger_left_joint",
            "gripper_finger_right_joint",
            "wheel_front_left_joint",
        ):
            self.assertIn(name, positions)

    def test_3_grasp_of_nothing_fails(self):
        response = self.call("grasp")
        self.assertFalse(response.success)
        self.assertIn("no part", response.message)
        response = self.call("open")
        self.assertTrue(response.success, response.message)
        width_mm = float(response.message.split("open at ")[1].split()[0])
        self.assertAlmostEqual(width_mm, 110.0, delta=0.5)

    def test_4_grasp_and_lift_a_block(self):
        a0 = block_positions()["a"]
        here = self.in_base(a0)
        self.assertAlmostEqual(here[0], 0.8, delta=0.01)
        above = (here[0], here[1], 0.25)
        grasp_at = (here[0], here[1], a0[2])
        result = self.execute(self.line(above, grasp_at, 3.0))
        self.assertEqual(
            result.error_code, FollowJointTrajectoryResult.SUCCESSFUL, result.error_string
        )
        response = self.call("grasp")
        self.assertTrue(response.success, response.message)
        self.assertIn("holding a part", response.message)
        lifted = (grasp_at[0], grasp_at[1], grasp_at[2] + 0.1)
        result = self.execute(self.line(grasp_at, lifted, 2.0))
        self.assertEqual(
            result.error_code, FollowJointTrajectoryResult.SUCCESSFUL, result.error_string
        )
        a1 = block_positions()["a"]
        self.assertAlmostEqual(a1[2] - a0[2], 0.1, delta=0.005)
        self.assertLess(np.linalg.norm(a1[:2] - a0[:2]), 0.005)

    def test_5_put_it_on_another(self):
        b = block_positions()["b"]
        on_b = self.in_base(b + np.array([0.0, 0.0, BLOCK_HEIGHT_M + 0.001]))
        a = self.in_base(block_positions()["a"])
        high = 0.35
        result = self.execute(self.line(a, (a[0], a[1], high), 1.5, steps=5))
        self.assertEqual(result.error_code, 0, result.error_string)
        result = self.execute(self.line((a[0], a[1], high), (on_b[0], on_b[1], high), 4.0))
        self.assertEqual(result.error_code, 0, result.error_string)
        result = self.execute(self.line((on_b[0], on_b[1], high), on_b, 3.0))
        self.assertEqual(result.error_code, 0, result.error_string)
        response = self.call("open")
        self.assertTrue(response.success, response.message)
        result = self.execute(self.line(on_b, (on_b[0], on_b[1], high), 2.0, steps=5))
        self.assertEqual(result.error_code, 0, result.error_string)
        # commanded: centred on b, one block higher, turned like b (the arm turned by 90 deg)
        commanded = Pose(Point(b[0], b[1], b[2] + BLOCK_HEIGHT_M), Quaternion())
        blocks = rospy.wait_for_message("sim/blocks", BlockStates, TIMEOUT_S)
        commanded.orientation = blocks.poses[blocks.names.index("b")].orientation
        response = self.check_tower(
            names=["a", "b"],
            expected_poses=[commanded, blocks.poses[blocks.names.index("b")]],
            position_tolerance_m=0.002,
        )
        self.assertTrue(response.settled)
        self.assertTrue(response.ok, response.message)
        self.assertLess(response.blocks[0].distance_m, 0.002)
        self.assertFalse(response.blocks[0].fell)
        # and the same check against a wrong place fails, naming the block
        wrong = Pose(Point(b[0] + 0.1, b[1], b[2] + BLOCK_HEIGHT_M), commanded.orientation)
        response = self.check_tower(names=["a"], expected_poses=[wrong])
        self.assertFalse(response.ok)
        self.assertTrue(response.blocks[0].fell)
        self.assertIn("block a", response.message)

    def test_6_settle_reports_every_block(self):
        response = self.settle(timeout_s=5.0)
        self.assertTrue(response.settled, response.message)
        self.assertEqual(sorted(b.name for b in response.blocks), ["a", "b", "c", "d"])
        for b in response.blocks:
            self.assertTrue(math.isnan(b.distance_m))
            self.assertFalse(b.fell)

    def test_7_render_named_cameras(self):
        folder = tempfile.mkdtemp()
        for camera in ("tower_front", "top"):
            path = os.path.join(folder, f"{camera}.png")
            response = self.render(camera=camera, width=160, height=120, path=path)
            self.assertTrue(response.success, response.message)
            with open(path, "rb") as stream:
                image = decode_png(stream.read())
            self.assertEqual(image.shape, (120, 160, 3))
            self.assertGreater(len(np.unique(image.reshape(-1, 3), axis=0)), 3)
        response = self.render(camera="nowhere", path=os.path.join(folder, "x.png"))
        self.assertFalse(response.success)
        self.assertIn("nowhere", response.message)


if __name__ == "__main__":
    rospy.init_node("rostest_arm_gripper")
    rostest.rosrun("shoring_sim", "sim_arm_and_gripper", ArmGripperTest)
