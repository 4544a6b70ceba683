#!/usr/bin/python3
"""Records arm_driver's traffic while the arm moves, then replays the log with a second
arm_driver (bus replay:FILE) and compares the joint states it publishes."""

import os
import shutil
import subprocess
import threading
import unittest

import actionlib
import rospy
import rostest
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectoryPoint

from shoring_msgs.msg import FollowJointTrajectoryAction, FollowJointTrajectoryGoal
from shoring_msgs.msg import FollowJointTrajectoryResult as Result

JOINTS = [f"arm_{i}_joint" for i in range(1, 7)]


class ReplayTest(unittest.TestCase):
    def test_replayed_log_gives_the_recorded_joint_states(self):
        rospy.init_node("rostest_arm_driver_replay")
        log = rospy.get_param("~log")
        client = actionlib.SimpleActionClient(
            "/arm_driver/follow_joint_trajectory", FollowJointTrajectoryAction
        )
        self.assertTrue(client.wait_for_server(rospy.Duration(30)))
        goal = FollowJointTrajectoryGoal()
        goal.trajectory.joint_names = JOINTS
        point = JointTrajectoryPoint()
        point.positions = [0.2, -0.3, 0.1, 0.4, -0.2, 0.3]
        point.time_from_start = rospy.Duration(1.0)
        goal.trajectory.points = [point]
        client.send_goal(goal)
        self.assertTrue(client.wait_for_result(rospy.Duration(15)))
        self.assertEqual(client.get_result().error_code, Result.SUCCESSFUL)
        rospy.sleep(0.5)
        live = rospy.wait_for_message("/joint_states", JointState, 5)
        rospy.sleep(0.3)  # a few SYNCs more, all at rest
        snapshot = log + ".snapshot"
        shutil.copyfile(log, snapshot)
        with open(snapshot) as f:
            lines = f.read().splitlines()
        self.assertGreater(len(lines), 500, "SYNC, RPDOs and TPDOs of about 2 s")
        self.assertTrue(all(line.startswith("(") for line in lines))

        replayed = {}
        done = threading.Event()

        def on_replayed(msg):
            replayed["last"] = msg
            done.set()

        rospy.Subscriber("/replayed_joint_states", JointState, on_replayed)
        replay = subprocess.Popen(
            [
                "rosrun",
                "shoring_can_driver",
                "arm_driver",
                "__name:=arm_replay",
                "_bus:=replay:" + snapshot,
                "_replay_speed:=0.0",
                "joint_states:=/replayed_joint_states",
            ]
        )
        try:
            self.assertTrue(done.wait(20), "the replaying driver published no joint states")
            rospy.sleep(1.0)  # the whole log is replayed at once; take a late state
            state = replayed["last"]
        finally:
            replay.terminate()
            replay.wait(10)
            os.remove(snapshot)
        self.assertEqual(list(state.name), JOINTS)
        for name, q_live, q_replayed in zip(JOINTS, live.position, state.position):
            self.assertAlmostEqual(q_replayed, q_live, delta=1e-9, msg=name)
        for name, q, target in zip(JOINTS, state.position, point.positions):
            self.assertAlmostEqual(q, target, delta=0.01, msg=name)


if __name__ == "__main__":
    rostest.rosrun("shoring_can_driver", "arm_driver_replays_a_recorded_log", ReplayTest)
