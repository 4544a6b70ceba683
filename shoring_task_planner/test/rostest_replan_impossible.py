#!/usr/bin/python3
"""A replan (~plan_from_state) with rejected actions of a tower that the offline reach table
proves impossible gives the same up-front answer as the first plan: ``impossible: level N
...``, nothing searched, rather than a search that runs to its time limit.

~node (str): the planner node; ~rejected (list of action strings); ~expect_message_contains.
"""

import os
import sys
import unittest

import rospy
import rostest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))

from shoring_common.ros.conversions import action_to_msg, state_to_msg  # noqa: E402
from shoring_common.terms import parse_atom  # noqa: E402

from shoring_msgs.srv import PlanFromState  # noqa: E402
from shoring_task_planner.ros.planner_node import load_problem_from_parameters  # noqa: E402


class ReplanImpossibleTest(unittest.TestCase):
    def test_replan_with_rejected_actions_is_impossible_before_any_search(self):
        node = rospy.get_param("~node")
        # the node's own problem, from the start: no block off the heap yet
        problem = load_problem_from_parameters(rospy.get_param(node))
        rejected = [action_to_msg(parse_atom(text)) for text in rospy.get_param("~rejected")]
        self.assertTrue(rejected)
        rospy.wait_for_service(f"{node}/plan_from_state", timeout=30.0)
        plan_from = rospy.ServiceProxy(f"{node}/plan_from_state", PlanFromState)
        plan = plan_from(state_to_msg(problem.init), -1, rejected).plan
        self.assertFalse(plan.found)
        self.assertIn(rospy.get_param("~expect_message_contains"), plan.message)
        self.assertEqual(plan.planning_steps, 0, plan.message)


if __name__ == "__main__":
    rospy.init_node("rostest_replan_impossible")
    rostest.rosrun("shoring_task_planner", "replan_impossible", ReplanImpossibleTest)
