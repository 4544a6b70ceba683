#!/usr/bin/python3
"""The dispatcher without planners: aborted goals whose reason names the missing service."""

import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from dispatcher_client import DispatcherClient, heap_state


class DispatcherWithoutPlanners(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_dispatcher_unavailable")
        cls.dispatcher = DispatcherClient()

    def test_move_to_names_the_navigation_service(self):
        status, result = self.dispatcher.check(heap_state(), "moveTo", "tower", "n", 1)
        self.assertEqual(status, GoalStatus.ABORTED)
        self.assertFalse(result.feasible)
        self.assertIn("navigation service move_base/make_plan is not available", result.reason)

    def test_put_names_the_arm_action(self):
        state = heap_state(robot=("position", "tower", "n", 1), holding="a")
        status, result = self.dispatcher.check(state, "putFirst", "a", 1, 1, 1)
        self.assertEqual(status, GoalStatus.ABORTED)
        self.assertIn("arm planner action arm_planner/pick_place is not available", result.reason)

    def test_finish_level_needs_neither(self):
        status, result = self.dispatcher.check(heap_state(), "finishLevel", 1)
        self.assertEqual(status, GoalStatus.SUCCEEDED)
        self.assertTrue(result.feasible)


if __name__ == "__main__":
    rostest.rosrun("shoring_grounding", "dispatcher_without_planners", DispatcherWithoutPlanners)
