#!/usr/bin/python3
"""The dispatcher's first checks, sent as soon as its server is up, while its planners start
late: answered (feasible), never aborted for a planner that is not up yet."""

import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from dispatcher_client import DispatcherClient, heap_state


class DispatcherWithLatePlanners(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_dispatcher_late_planners")
        cls.dispatcher = DispatcherClient(wait_s=120.0)

    def test_the_first_checks_are_answered(self):
        status, result = self.dispatcher.check(heap_state(), "moveTo", "tower", "n", 3)
        self.assertEqual(status, GoalStatus.SUCCEEDED, result.reason)
        self.assertTrue(result.feasible, result.reason)
        state = heap_state(robot=("position", "tower", "n", 1), holding="a")
        status, result = self.dispatcher.check(state, "putFirst", "a", 1, 1, 1)
        self.assertEqual(status, GoalStatus.SUCCEEDED, result.reason)
        self.assertNotIn("not available", result.reason)


if __name__ == "__main__":
    rostest.rosrun("shoring_grounding", "dispatcher_with_late_planners", DispatcherWithLatePlanners)
