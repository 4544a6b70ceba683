#!/usr/bin/python3
"""A GeometricCheck action server for tests: rejects the actions that match ~reject patterns.

~action_name (str, "geometric_check"): the action server name
~reject (list of str): Prolog patterns, e.g. "putFirst(_,1,_,1)" (level 1, direction 1)
~thesis_rule (bool): also apply the placement rule of thesis 6.1 to put actions
~die_after (int, 0): shut the node down after answering this many goals (0: never)
Sets ~checked (int), the number of goals answered so far.
"""

import actionlib
import rospy
from shoring_common.ros.conversions import msg_to_action, msg_to_atoms
from shoring_common.terms import format_term, parse_pattern

from shoring_msgs.msg import GeometricCheckAction, GeometricCheckResult
from shoring_task_planner.domains import shoring
from shoring_task_planner.matching import reference_bindings
from shoring_task_planner.strips import State


class RejectingServer:
    def __init__(self):
        self.patterns = [parse_pattern(p) for p in rospy.get_param("~reject", [])]
        self.rule = shoring.ThesisPlacementRule() if rospy.get_param("~thesis_rule", True) else None
        self.checked = 0
        self.die_after = rospy.get_param("~die_after", 0)
        self.server = actionlib.SimpleActionServer(
            rospy.get_param("~action_name", "geometric_check"),
            GeometricCheckAction,
            self.execute,
            auto_start=False,
        )
        self.server.start()

    def execute(self, goal):
        action = msg_to_action(goal.action)
        result = GeometricCheckResult(feasible=True)
        if any(
            next(reference_bindings((p,), (), [action]), None) is not None for p in self.patterns
        ):
            result.feasible, result.reason = (
                False,
                f"{format_term(action)} is blocked by an obstacle",
            )
        elif self.rule is not None:
            state = State.from_atoms(shoring.domain(), msg_to_atoms(goal.state))
            verdict = self.rule(state, action)
            result.feasible, result.reason = verdict.feasible, verdict.reason
        self.checked += 1
        rospy.set_param("~checked", self.checked)
        if self.die_after and self.checked > self.die_after:
            rospy.signal_shutdown(f"told to stop after {self.die_after} goals")
            return  # the goal stays unanswered, as with a crashed server
        self.server.set_succeeded(result)


if __name__ == "__main__":
    rospy.init_node("geometric_check_server")
    RejectingServer()
    rospy.spin()
