#!/usr/bin/python3
"""~plan_from_state: the planner node plans from a given state (what the executor asks after a
deviation). The state half way up the tower gives the rest of the first plan; a rejected action
(one that failed when it was executed) is left out of the new plan; a bad atom and a too small
length bound give no plan, with the reason."""

import os
import sys
import threading
import unittest

import rospy
import rostest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))

from shoring_common.ros.conversions import action_to_msg, msg_to_action, state_to_msg  # noqa: E402

from shoring_msgs.msg import AbstractAction, AbstractState, Atom, Plan  # noqa: E402
from shoring_msgs.srv import PlanFromState  # noqa: E402
from shoring_task_planner.problem_io import load_problem  # noqa: E402
from shoring_task_planner.search import CompiledProblem  # noqa: E402
from shoring_task_planner.strips import State, apply_effects  # noqa: E402

PROBLEM = os.path.join(HERE, "..", "problems", "shoring_table6_1_variant4.yaml")


def replay(problem, plan):
    compiled = CompiledProblem(problem)
    table = compiled.initial
    for action in plan:
        for name, match in compiled.matchers:
            if name != action[0]:
                continue
            found = [e for e in match(table) if e[0] == action]
            if found:
                table = apply_effects(table, found[0][1], found[0][2])
                break
    return State(compiled.domain, table)


class PlanFromStateTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_plan_from_state")
        received = threading.Event()
        cls.first = None

        def on_plan(msg):
            if cls.first is None:
                cls.first = msg
                received.set()

        rospy.Subscriber("/planner/plan", Plan, on_plan)
        assert received.wait(60.0), "no plan was published"
        rospy.wait_for_service("/planner/plan_from_state", timeout=30.0)
        cls.plan_from = rospy.ServiceProxy("/planner/plan_from_state", PlanFromState)
        cls.problem = load_problem(PROBLEM)

    def test_half_way_state_plans_the_rest(self):
        first = [msg_to_action(a) for a in self.first.actions]
        self.assertEqual(len(first), 18)
        state = replay(self.problem, first[:10])
        # a caller that names only the fields it knows (rejected_actions left empty)
        plan = self.plan_from(state=state_to_msg(state), length_bound=9).plan
        self.assertTrue(plan.found, plan.message)
        self.assertEqual(list(plan.action_strings), list(self.first.action_strings[10:]))
        self.assertEqual(plan.length_bound, 9)

    def test_a_rejected_action_is_not_chosen(self):
        first = [msg_to_action(a) for a in self.first.actions]
        state = replay(self.problem, first[:9])  # level 1 done; next: moveTo(heap,c,1)
        self.assertEqual(first[9], ("moveTo", "heap", "c", 1))
        rejected = [action_to_msg(first[9])]
        plan = self.plan_from(state_to_msg(state), 9, rejected).plan
        self.assertTrue(plan.found, plan.message)
        actions = [msg_to_action(a) for a in plan.actions]
        self.assertNotIn(first[9], actions)
        self.assertEqual(len(actions), 9)  # another heap position: no longer a plan
        self.assertEqual(actions[0][:2], ("moveTo", "heap"))
        self.assertNotEqual(list(plan.action_strings), list(self.first.action_strings[9:]))
        # the rejection is for that plan only: without it, the rest of the first plan again
        plan = self.plan_from(state=state_to_msg(state), length_bound=9).plan
        self.assertEqual(list(plan.action_strings), list(self.first.action_strings[9:]))

    def test_rejecting_every_way_leaves_no_plan(self):
        first = [msg_to_action(a) for a in self.first.actions]
        state = replay(self.problem, first[:17])  # only finishLevel(2) is left
        rejected = [action_to_msg(first[17])]
        plan = self.plan_from(state_to_msg(state), 1, rejected).plan
        self.assertFalse(plan.found)

    def test_a_rejected_action_without_a_name_is_refused(self):
        state = replay(self.problem, [])
        plan = self.plan_from(state_to_msg(state), -1, [AbstractAction(name="", args=[])]).plan
        self.assertFalse(plan.found)
        self.assertIn("rejected_actions", plan.message)

    def test_too_small_a_bound_finds_nothing(self):
        first = [msg_to_action(a) for a in self.first.actions]
        state = replay(self.problem, first[:10])
        plan = self.plan_from(state=state_to_msg(state), length_bound=5).plan
        self.assertFalse(plan.found)
        self.assertIn("length bound 5", plan.message)

    def test_a_bad_atom_is_named(self):
        state = AbstractState(atoms=[Atom(name="teleported", args=["a"])])
        plan = self.plan_from(state=state, length_bound=-1).plan
        self.assertFalse(plan.found)
        self.assertIn("teleported", plan.message)


if __name__ == "__main__":
    rostest.rosrun("shoring_task_planner", "plan_from_state", PlanFromStateTest)
