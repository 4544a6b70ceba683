#!/usr/bin/python3
"""A GeometricCheck server that fails the way a real one can, for the planner's fault rostests.

~action_name (str, "geometric_check")
~mode (str): "abort": aborts every check with ~reason (a planner it needs is missing);
             "freeze": answers ~answer_first goals (feasible), then stops its own process
             (SIGSTOP: alive, connected, silent); "kill": answers ~answer_first goals, then
             kills its own process (SIGKILL: gone without a goodbye).
"""

import os
import signal

import actionlib
import rospy

from shoring_msgs.msg import GeometricCheckAction, GeometricCheckResult


class FaultServer:
    def __init__(self):
        self.mode = rospy.get_param("~mode")
        if self.mode not in ("abort", "freeze", "kill"):
            raise SystemExit(f"~mode must be abort, freeze or kill, got {self.mode!r}")
        self.reason = rospy.get_param(
            "~reason", "navigation service move_base/make_plan is not available"
        )
        self.answer_first = int(rospy.get_param("~answer_first", 3))
        self.answered = 0
        self.server = actionlib.SimpleActionServer(
            rospy.get_param("~action_name", "geometric_check"),
            GeometricCheckAction,
            self.execute,
            auto_start=False,
        )
        self.server.start()

    def execute(self, _goal):
        if self.mode == "abort":
            self.server.set_aborted(GeometricCheckResult(False, self.reason, 0.0), self.reason)
            return
        if self.answered >= self.answer_first:
            rospy.logwarn("fault_server: %s now", self.mode)
            os.kill(os.getpid(), signal.SIGSTOP if self.mode == "freeze" else signal.SIGKILL)
        self.answered += 1
        self.server.set_succeeded(GeometricCheckResult(True, "", 1.0))


if __name__ == "__main__":
    rospy.init_node("fault_server")
    FaultServer()
    rospy.spin()
