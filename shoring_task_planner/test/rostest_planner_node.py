#!/usr/bin/python3
"""Checks the latched ~plan of the planner node against the expectations given as parameters.

~plan_topic (str), ~expect_found (bool), ~expect_length (int, -1 skip),
~expect_verifier (str, "" skip), ~expect_steps (int, -1 skip),
~expect_first_level_direction (int, -1 skip), ~forbidden (list of action strings),
~expect_message_contains (str, "" skip), ~server_checked_param (str, "" skip),
~server_checked_calls (bool, false: the server's count equals the plan's checks; true: it
equals the plan's verifier calls, the checks that missed the cache),
~same_as_topic (str, "" skip): the plan published there (by another search) has the same
actions, planning steps and geometric checks, and at most as many verifier calls (pid's
workers also search subtrees after the answer).
"""

import threading
import unittest

import rospy
import rostest
from shoring_common.terms import parse_atom

from shoring_msgs.msg import Plan

TIMEOUT_S = 60.0


class PlannerNodeTest(unittest.TestCase):
    def setUp(self):
        self.received = threading.Event()
        self.plan = None
        rospy.Subscriber(rospy.get_param("~plan_topic", "/planner/plan"), Plan, self._on_plan)
        self.assertTrue(self.received.wait(TIMEOUT_S), "no plan was published")

    def _on_plan(self, msg):
        self.plan = msg
        self.received.set()

    def test_plan_meets_expectations(self):
        plan = self.plan
        self.assertEqual(plan.found, rospy.get_param("~expect_found", True), plan.message)
        self.assertEqual(len(plan.actions), len(plan.action_strings))
        self.assertEqual(plan.length, len(plan.actions))
        expect_length = rospy.get_param("~expect_length", -1)
        if expect_length >= 0:
            self.assertEqual(plan.length, expect_length)
        expect_verifier = rospy.get_param("~expect_verifier", "")
        if expect_verifier:
            self.assertEqual(plan.verifier, expect_verifier)
        expect_steps = rospy.get_param("~expect_steps", -1)
        if expect_steps >= 0:
            self.assertEqual(plan.planning_steps, expect_steps)
        for forbidden in rospy.get_param("~forbidden", []):
            # a whole action: an unquoted YAML list splits moveTo(tower,n,2) at its commas
            parse_atom(forbidden)
            self.assertNotIn(forbidden, plan.action_strings)
        direction = rospy.get_param("~expect_first_level_direction", -1)
        if direction >= 0:
            first_puts = [a for a in plan.actions if a.name == "putFirst" and a.args[1] == "1"]
            self.assertEqual(len(first_puts), 1, plan.action_strings)
            self.assertEqual(first_puts[0].args[3], str(direction), plan.action_strings)
        fragment = rospy.get_param("~expect_message_contains", "")
        if fragment:
            self.assertIn(fragment, plan.message)
        checked_param = rospy.get_param("~server_checked_param", "")
        if checked_param:
            checked = rospy.get_param(checked_param)
            if rospy.get_param("~server_checked_calls", False):
                self.assertEqual(checked, plan.verifier_calls)
                self.assertGreaterEqual(plan.verifier_calls, plan.length)
            else:
                self.assertEqual(checked, plan.geometric_checks)
            self.assertGreaterEqual(plan.geometric_checks, plan.length)
        other_topic = rospy.get_param("~same_as_topic", "")
        if other_topic:
            other = rospy.wait_for_message(other_topic, Plan, TIMEOUT_S)
            self.assertTrue(other.found, other.message)
            self.assertNotEqual(other.search, plan.search)
            self.assertEqual(list(plan.action_strings), list(other.action_strings))
            self.assertEqual(plan.planning_steps, other.planning_steps)
            self.assertEqual(plan.geometric_checks, other.geometric_checks)
            self.assertGreaterEqual(plan.verifier_calls, other.verifier_calls)


if __name__ == "__main__":
    rospy.init_node("planner_node_test")
    rostest.rosrun("shoring_task_planner", "planner_node", PlannerNodeTest)
