"""ROS helpers of the shoring_sim rostests: the arm action, the gripper services, block poses."""

import math

import actionlib
import numpy as np
import rospy
from arm_poses import tool_down
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectoryPoint

from shoring_msgs.msg import BlockStates, FollowJointTrajectoryAction, FollowJointTrajectoryGoal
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


class SimClient:
    """Mixin of a unittest.TestCase talking to the shoring_sim node."""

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
