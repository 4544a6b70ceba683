#!/usr/bin/python3
"""rostest: arm_planner executes a pick and a place on shoring_can_driver's arm_driver and
gripper_driver (real nodes on simulated CANopen devices), every connection by its default name.

The block poses are given in `map`, which a static transform puts 2 m ahead of the robot, turned:
the planner transforms them with tf at the time of the request.
"""

import math
import threading
import unittest

import actionlib
import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PoseStamped, TransformStamped
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from shoring_msgs.msg import PlanPickPlaceAction, PlanPickPlaceGoal

JOINTS = [f"arm_{i}_joint" for i in range(1, 7)]
# base_link in map: (2.0, 1.0), turned by 0.5 rad.
BASE_X_M, BASE_Y_M, BASE_YAW_RAD = 2.0, 1.0, 0.5
OPEN_M, PART_M = 0.110, 0.080  # gripper_driver.launch opens to 110 mm; the simulated part: 80 mm


def map_pose(forward_m, left_m, z_m, yaw_rad):
    """The pose in `map` of a point given in base_link (forward, left, up) and a yaw."""
    c, s = math.cos(BASE_YAW_RAD), math.sin(BASE_YAW_RAD)
    pose = PoseStamped()
    pose.header.frame_id = "map"
    pose.pose.position.x = BASE_X_M + c * forward_m - s * left_m
    pose.pose.position.y = BASE_Y_M + s * forward_m + c * left_m
    pose.pose.position.z = z_m
    yaw = BASE_YAW_RAD + yaw_rad
    pose.pose.orientation.z = math.sin(yaw / 2)
    pose.pose.orientation.w = math.cos(yaw / 2)
    return pose


class ArmExecutionTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_arm_execution")
        cls.lock = threading.Lock()
        cls.arm = None
        cls.fingers = None
        cls.bus_ok = False
        rospy.Subscriber("/joint_states", JointState, cls.on_joint_state)
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diagnostics)
        cls.broadcaster = tf2_ros.StaticTransformBroadcaster()
        frame = TransformStamped()
        frame.header.stamp = rospy.Time.now()
        frame.header.frame_id = "map"
        frame.child_frame_id = "base_link"
        frame.transform.translation.x = BASE_X_M
        frame.transform.translation.y = BASE_Y_M
        frame.transform.rotation.z = math.sin(BASE_YAW_RAD / 2)
        frame.transform.rotation.w = math.cos(BASE_YAW_RAD / 2)
        cls.broadcaster.sendTransform(frame)
        cls.client = actionlib.SimpleActionClient("/arm_planner/pick_place", PlanPickPlaceAction)
        assert cls.client.wait_for_server(rospy.Duration(60)), "no arm_planner/pick_place"
        rospy.wait_for_service("/gripper_driver/sim/insert_part", 30)
        rospy.wait_for_service("/gripper_driver/grasp", 30)
        deadline = rospy.Time.now() + rospy.Duration(60)
        while rospy.Time.now() < deadline:
            with cls.lock:
                if cls.bus_ok and cls.arm is not None and cls.fingers is not None:
                    break
            rospy.sleep(0.1)
        assert cls.bus_ok and cls.arm is not None, "arm_driver not ready"
        assert cls.fingers is not None, "no joint_states of the gripper"

    @classmethod
    def on_joint_state(cls, msg):
        positions = dict(zip(msg.name, msg.position))
        with cls.lock:
            if all(name in positions for name in JOINTS):
                cls.arm = [positions[name] for name in JOINTS]
            fingers = [q for name, q in positions.items() if name.startswith("gripper_finger")]
            if fingers:
                cls.fingers = fingers[0]

    @classmethod
    def on_diagnostics(cls, msg):
        with cls.lock:
            for status in msg.status:
                if status.name == "/arm_driver: bus arm":
                    cls.bus_ok = status.level == DiagnosticStatus.OK

    def wait_for_arm(self, target, tolerance_rad=0.02, timeout_s=10.0):
        """Waits until joint_states reach `target`; returns the last positions."""
        deadline = rospy.Time.now() + rospy.Duration(timeout_s)
        while True:
            with self.lock:
                arm = list(self.arm)
            if max(abs(a - b) for a, b in zip(arm, target)) <= tolerance_rad:
                return arm
            if rospy.Time.now() > deadline:
                return arm
            rospy.sleep(0.05)

    def gripper_width_m(self):
        with self.lock:
            return 2.0 * self.fingers  # one finger's travel from the middle

    def send(self, operation, pose):
        goal = PlanPickPlaceGoal()
        goal.operation = operation
        goal.block_pose = pose
        goal.execute = True  # start_positions empty: from the arm's joint_states
        self.client.send_goal(goal)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(120)))
        return self.client.get_result()

    def sim(self, name):
        response = rospy.ServiceProxy("/gripper_driver/sim/" + name, Trigger)()
        self.assertTrue(response.success, response.message)

    def assert_arm_at(self, target):
        arm = self.wait_for_arm(target)
        for name, q, want in zip(JOINTS, arm, target):
            self.assertAlmostEqual(q, want, delta=0.02, msg=name)

    def test_1_picks_and_places_a_block_given_in_map(self):
        with self.lock:
            start = list(self.arm)
        self.sim("insert_part")
        picked = self.send(PlanPickPlaceGoal.PICK, map_pose(0.8, 0.0, 0.05, 0.0))
        self.assertTrue(picked.success, f"{picked.reason}: {picked.message}")
        self.assertEqual(list(picked.segment_names), ["transfer", "approach", "lift"])
        # Planned from where the arm stood, and executed to the end of the lift.
        for q, q0 in zip(picked.trajectory.points[0].positions, start):
            self.assertAlmostEqual(q, q0, delta=0.02)
        self.assert_arm_at(picked.trajectory.points[-1].positions)
        # The gripper holds the part.
        self.assertAlmostEqual(self.gripper_width_m(), PART_M, delta=0.004)

        placed = self.send(PlanPickPlaceGoal.PLACE, map_pose(0.65, 0.25, 0.05, 0.3))
        self.assertTrue(placed.success, f"{placed.reason}: {placed.message}")
        self.assertEqual(list(placed.segment_names), ["transfer", "descend", "retreat"])
        for q, q0 in zip(placed.trajectory.points[0].positions, picked.trajectory.points[-1].positions):
            self.assertAlmostEqual(q, q0, delta=0.02)
        self.assert_arm_at(placed.trajectory.points[-1].positions)
        self.assertAlmostEqual(self.gripper_width_m(), OPEN_M, delta=0.004)

    def test_2_a_grasp_without_a_part_fails_with_the_arm_at_the_block(self):
        self.sim("remove_part")
        result = self.send(PlanPickPlaceGoal.PICK, map_pose(0.7, -0.2, 0.05, 0.0))
        self.assertFalse(result.success)
        self.assertEqual(result.reason, "grasp_failed", result.message)
        self.assertIn("no part", result.message)
        self.assertIn("/gripper_driver/grasp", result.message)
        # The arm stopped at the bottom of the approach and stays there.
        self.assertEqual(result.segment_names[1], "approach")
        bottom = result.segments[1].points[-1].positions
        self.assert_arm_at(bottom)
        rospy.sleep(1.0)
        self.assert_arm_at(bottom)


if __name__ == "__main__":
    rostest.rosrun("shoring_arm", "rostest_arm_execution", ArmExecutionTest)
