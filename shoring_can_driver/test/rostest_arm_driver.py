#!/usr/bin/python3
"""rostest of arm_driver with simulated joints: trajectory, fault mid-trajectory, recovery."""

import threading
import unittest

import actionlib
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectoryPoint

from shoring_msgs.msg import FollowJointTrajectoryAction, FollowJointTrajectoryGoal
from shoring_msgs.msg import FollowJointTrajectoryResult as Result

JOINTS = [f"arm_{i}_joint" for i in range(1, 7)]
NODE = "/arm_driver"


def goal_to(positions, duration_s, names=None):
    goal = FollowJointTrajectoryGoal()
    goal.trajectory.joint_names = names or JOINTS
    point = JointTrajectoryPoint()
    point.positions = positions
    point.time_from_start = rospy.Duration(duration_s)
    goal.trajectory.points = [point]
    return goal


class ArmDriverTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_arm_driver")
        # Node that owns the simulators' services: arm_driver itself with ~simulate, or a
        # separate device_simulator.
        cls.sim_ns = rospy.get_param("~sim_ns", NODE)
        rospy.wait_for_service(cls.sim_ns + "/sim/arm_3_joint/fault", 30)
        cls.lock = threading.Lock()
        cls.joint_state = None
        cls.diagnostics = {}
        rospy.Subscriber("/joint_states", JointState, cls.on_joint_state)
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diagnostics)
        cls.client = actionlib.SimpleActionClient(
            NODE + "/follow_joint_trajectory", FollowJointTrajectoryAction
        )
        assert cls.client.wait_for_server(rospy.Duration(30)), "no action server"
        rospy.wait_for_service(NODE + "/recover", 30)
        # The driver may still be booting the chain (or waiting for the drives to appear).
        deadline = rospy.Time.now() + rospy.Duration(30)
        while rospy.Time.now() < deadline:
            with cls.lock:
                bus = cls.diagnostics.get(NODE + ": bus arm")
            if bus is not None and bus.level == DiagnosticStatus.OK:
                break
            rospy.sleep(0.1)
        assert bus is not None and bus.level == DiagnosticStatus.OK, f"arm not ready: {bus}"

    @classmethod
    def on_joint_state(cls, msg):
        with cls.lock:
            cls.joint_state = msg

    @classmethod
    def on_diagnostics(cls, msg):
        with cls.lock:
            for status in msg.status:
                cls.diagnostics[status.name] = status

    def positions(self):
        deadline = rospy.Time.now() + rospy.Duration(10)
        while rospy.Time.now() < deadline:
            with self.lock:
                if self.joint_state is not None:
                    return dict(zip(self.joint_state.name, self.joint_state.position))
            rospy.sleep(0.05)
        self.fail("no joint_states")

    def call(self, name, ns=NODE):
        return rospy.ServiceProxy(ns + "/" + name, Trigger)()

    def test_1_joint_states_name_all_six_joints(self):
        self.assertEqual(sorted(self.positions()), JOINTS)

    def test_2_follows_a_trajectory(self):
        target = [0.3, -0.2, 0.25, 0.1, -0.15, 0.2]
        goal = goal_to(target, 1.5)
        self.client.send_goal(goal)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(15)))
        result = self.client.get_result()
        self.assertEqual(result.error_code, Result.SUCCESSFUL, result.error_string)
        rospy.sleep(0.2)
        reached = self.positions()
        for name, q in zip(JOINTS, target):
            self.assertAlmostEqual(reached[name], q, delta=0.01, msg=name)

    def test_3_joint_fault_mid_trajectory_aborts_with_the_cause(self):
        start = self.positions()["arm_1_joint"]
        self.client.send_goal(goal_to([-0.4, 0.3, -0.3, 0.4, 0.2, -0.3], 3.0))
        rospy.sleep(1.0)
        self.assertTrue(self.call("sim/arm_3_joint/fault", self.sim_ns).success)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(10)))
        result = self.client.get_result()
        self.assertEqual(self.client.get_state(), actionlib.GoalStatus.ABORTED)
        # control_msgs has no code of its own for a hardware fault.
        self.assertEqual(result.error_code, Result.PATH_TOLERANCE_VIOLATED)
        self.assertTrue(result.error_string.startswith("hardware fault: "), result.error_string)
        self.assertIn("arm_3_joint", result.error_string)
        self.assertIn("0x8611", result.error_string)
        # The arm stopped part way. The abort can reach the client before the Quick stop
        # that the next SYNC carries has acted: let it act, then the arm stands still.
        rospy.sleep(0.3)
        stopped = self.positions()["arm_1_joint"]
        rospy.sleep(0.5)
        self.assertAlmostEqual(self.positions()["arm_1_joint"], stopped, delta=1e-6)
        self.assertGreater(abs(stopped - start), 0.05)
        self.assertGreater(abs(stopped - -0.4), 0.05)
        # Diagnostics report the fault.
        deadline = rospy.Time.now() + rospy.Duration(5)
        level = None
        while rospy.Time.now() < deadline:
            with self.lock:
                status = self.diagnostics.get(NODE + ": arm_3_joint")
            if status is not None and status.level == DiagnosticStatus.ERROR:
                level = status.level
                break
            rospy.sleep(0.1)
        self.assertEqual(level, DiagnosticStatus.ERROR)
        # A new goal is rejected until the arm is recovered.
        self.client.send_goal(goal_to([0.0] * 6, 2.0))
        self.client.wait_for_result(rospy.Duration(5))
        self.assertEqual(self.client.get_state(), actionlib.GoalStatus.REJECTED)
        self.assertIn("fault", self.client.get_result().error_string)
        recovered = self.call("recover")
        self.assertTrue(recovered.success, recovered.message)
        self.client.send_goal(goal_to([0.0] * 6, 2.0))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(15)))
        self.assertEqual(self.client.get_result().error_code, Result.SUCCESSFUL)

    def test_4_invalid_goals_are_rejected_with_control_msgs_codes(self):
        self.client.send_goal(goal_to([0.0], 1.0, names=["gripper_joint"]))
        self.client.wait_for_result(rospy.Duration(5))
        self.assertEqual(self.client.get_state(), actionlib.GoalStatus.REJECTED)
        self.assertEqual(self.client.get_result().error_code, Result.INVALID_JOINTS)
        self.client.send_goal(goal_to([0.0, 0.0, 9.0, 0.0, 0.0, 0.0], 1.0))
        self.client.wait_for_result(rospy.Duration(5))
        self.assertEqual(self.client.get_result().error_code, Result.INVALID_GOAL)
        self.assertIn("outside its limits", self.client.get_result().error_string)

    def test_5_halt_then_recover(self):
        self.client.send_goal(goal_to([0.5] * 6, 3.0))
        rospy.sleep(0.5)
        self.assertTrue(self.call("halt").success)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(5)))
        self.assertEqual(self.client.get_result().error_code, Result.PATH_TOLERANCE_VIOLATED)
        self.assertIn("halt", self.client.get_result().error_string)
        self.assertTrue(self.call("recover").success)

    def test_6_drive_that_reboots_mid_trajectory_aborts_naming_it(self):
        self.client.send_goal(goal_to([0.4, -0.3, 0.3, -0.4, 0.3, 0.3], 3.0))
        rospy.sleep(1.0)
        self.assertTrue(self.call("sim/arm_5_joint/reboot", self.sim_ns).success)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(10)))
        self.assertEqual(self.client.get_state(), actionlib.GoalStatus.ABORTED)
        result = self.client.get_result()
        self.assertEqual(result.error_code, Result.PATH_TOLERANCE_VIOLATED)
        self.assertTrue(result.error_string.startswith("hardware fault: "), result.error_string)
        self.assertIn("arm_5_joint", result.error_string)
        # Found from the boot-up message, not from a heartbeat that stopped coming.
        self.assertIn("boot-up", result.error_string)
        self.assertNotIn("lost", result.error_string)
        # The other joints stand still (once the Quick stop of the next SYNC has acted).
        rospy.sleep(0.3)
        stopped = self.positions()["arm_1_joint"]
        rospy.sleep(0.5)
        self.assertAlmostEqual(self.positions()["arm_1_joint"], stopped, delta=1e-6)
        recovered = self.call("recover")
        self.assertTrue(recovered.success, recovered.message)
        self.client.send_goal(goal_to([0.0] * 6, 2.0))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(15)))
        self.assertEqual(self.client.get_result().error_code, Result.SUCCESSFUL)

    def test_7_drive_that_drops_to_pre_operational_aborts_naming_it(self):
        self.client.send_goal(goal_to([0.3, 0.3, -0.3, 0.3, -0.3, 0.3], 3.0))
        rospy.sleep(1.0)
        self.assertTrue(self.call("sim/arm_2_joint/enter_preoperational", self.sim_ns).success)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(10)))
        self.assertEqual(self.client.get_state(), actionlib.GoalStatus.ABORTED)
        result = self.client.get_result()
        self.assertIn("arm_2_joint", result.error_string)
        self.assertIn("pre-operational", result.error_string)
        recovered = self.call("recover")
        self.assertTrue(recovered.success, recovered.message)


if __name__ == "__main__":
    rostest.rosrun("shoring_can_driver", "arm_driver_follows_and_aborts_on_fault", ArmDriverTest)
