#!/usr/bin/python3
"""A frozen move_base (SIGSTOP) is named as the cause by the dispatcher and the planner."""

import os
import signal
import unittest
import xmlrpc.client

import actionlib
import rosgraph
import rosnode
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from std_srvs.srv import Trigger

from shoring_msgs.msg import (
    AbstractAction,
    AbstractState,
    Atom,
    GeometricCheckAction,
    GeometricCheckGoal,
)

MARGIN_S = 20.0  # a loaded machine: the bound says "ends after the timeout", not how fast


def atom(*parts):
    return Atom(name=parts[0], args=[str(p) for p in parts[1:]])


def tower_state():
    """Every block on the heap, the robot at the tower's position n 1 (the problem's start)."""
    atoms = [atom("block", b, "heap", 0, 0) for b in "abcd"]
    return AbstractState(atoms=atoms + [atom("direction", 1, 0), atom("position", "tower", "n", 1)])


def node_pid(name):
    uri = rosnode.get_api_uri(rosgraph.Master("/rostest_move_base_frozen"), name)
    code, message, pid = xmlrpc.client.ServerProxy(uri).getPid("/rostest_move_base_frozen")
    if code != 1:
        raise RuntimeError(f"no pid of {name}: {message}")
    return pid


class FrozenMoveBase(unittest.TestCase):
    def setUp(self):
        rospy.wait_for_service("/move_base/make_plan", timeout=60)
        rospy.wait_for_service("/planner/replan", timeout=60)
        self.check_client = actionlib.SimpleActionClient("/geometric_check", GeometricCheckAction)
        self.assertTrue(self.check_client.wait_for_server(rospy.Duration(60)), "no dispatcher")
        self.make_plan_timeout_s = rospy.get_param("~make_plan_timeout_s")
        self.status_timeout_s = rospy.get_param("~status_timeout_s")
        self.pid = node_pid("/move_base")

    def check(self, execute=False, timeout_s=120.0):
        goal = GeometricCheckGoal(
            state=tower_state(),
            action=AbstractAction(name="moveTo", args=["heap", "a", "1"]),
            execute=execute,
        )
        start = rospy.get_time()
        self.check_client.send_goal(goal)
        self.assertTrue(self.check_client.wait_for_result(rospy.Duration(timeout_s)), "no answer")
        return (
            self.check_client.get_state(),
            self.check_client.get_result(),
            rospy.get_time() - start,
        )

    def feasible_move(self, within_s):
        """The moveTo check says feasible within ``within_s`` (move_base has its map then)."""
        deadline = rospy.get_time() + within_s
        while True:
            status, result, _ = self.check()
            if status == GoalStatus.SUCCEEDED and result.feasible:
                return
            if rospy.get_time() > deadline:
                self.fail(f"moveTo not feasible: status {status}, {result.reason}")
            rospy.sleep(1.0)

    def test_a_frozen_move_base_is_named_as_the_cause(self):
        self.feasible_move(60.0)  # the setup works before the freeze
        os.kill(self.pid, signal.SIGSTOP)
        try:
            # Check: make_plan gets no answer.
            status, result, seconds = self.check()
            self.assertEqual(status, GoalStatus.ABORTED, result.reason)
            self.assertFalse(result.feasible)
            self.assertIn(
                f"navigation service move_base/make_plan gave no answer within "
                f"{self.make_plan_timeout_s:g} s",
                result.reason,
            )
            self.assertGreaterEqual(seconds, self.make_plan_timeout_s - 0.5)
            self.assertLess(seconds, self.make_plan_timeout_s + MARGIN_S)
            # Execute: the move_base action goes silent.
            status, result, seconds = self.check(execute=True)
            self.assertEqual(status, GoalStatus.ABORTED, result.reason)
            self.assertIn("action server move_base sent no status", result.reason)
            self.assertIn("~status_timeout_s", result.reason)
            self.assertLess(seconds, self.status_timeout_s + MARGIN_S)
            # The planner ends its planning with that cause.
            answer = rospy.ServiceProxy("/planner/replan", Trigger)()
            self.assertFalse(answer.success, answer.message)
            self.assertIn("move_base/make_plan gave no answer", answer.message)
            self.assertNotIn("no plan", answer.message)
        finally:
            os.kill(self.pid, signal.SIGCONT)
        # Thawed, move_base answers again.
        self.feasible_move(60.0)


if __name__ == "__main__":
    rospy.init_node("rostest_move_base_frozen")
    rostest.rosrun("shoring_tests", "frozen_move_base_is_named", FrozenMoveBase)
