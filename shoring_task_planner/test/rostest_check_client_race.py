#!/usr/bin/python3
"""The planner's GeometricCheck client against a server that answers at once, asked many
checks in a row, with transition callbacks that run late (as on a loaded machine).

SimpleActionClient keeps one ``simple_state`` for all goals. A transition callback of the
previous goal that has passed its "is this the goal I track" test when send_goal() starts
the next goal sets that shared state to DONE for the new, still PENDING goal. Here the
callback thread is made to pause right after that test (LateCallbackClient), which turns
the start-up race seen in about one mission in twenty into one that every check can meet.

~checks (int, 20): checks asked; ~callback_delay_s (float, 0.3): the pause, longer than the
slices in which a waiting caller looks at the goal handle.
"""

import threading
import time
import unittest

import actionlib
import rospy
import rostest

from shoring_msgs.msg import GeometricCheckAction
from shoring_task_planner.ros.geometric_check import GeometricCheckVerifier

ACTION = "/geometric_check"


class LateCallbackClient(actionlib.SimpleActionClient):
    """Callback threads read which goal is tracked, then pause ``delay_s`` before acting."""

    def __init__(self, name, spec, delay_s):
        self._delay_s = delay_s
        self._sender = threading.current_thread()
        super().__init__(name, spec)

    @property
    def gh(self):
        handle = self.__dict__.get("_tracked")
        if handle is not None and threading.current_thread() is not self._sender:
            time.sleep(self._delay_s)
        return handle

    @gh.setter
    def gh(self, handle):
        self.__dict__["_tracked"] = handle


class CheckClientRaceTest(unittest.TestCase):
    def _ask_many(self, verifier):
        checks = rospy.get_param("~checks", 20)
        verifier.wait_for_server(30.0)
        verdicts = []
        for index in range(checks):
            action = ("moveTo", "heap", "a", index)
            verdicts.append(verifier(frozenset(), action))
        self.assertEqual(len(verdicts), checks)
        self.assertTrue(all(v.feasible for v in verdicts))

    def test_every_check_is_answered_with_late_callbacks(self):
        client = LateCallbackClient(
            ACTION, GeometricCheckAction, rospy.get_param("~callback_delay_s", 0.3)
        )
        self._ask_many(GeometricCheckVerifier(ACTION, answer_timeout_s=10.0, client=client))

    def test_every_check_is_answered_with_the_plain_client(self):
        self._ask_many(GeometricCheckVerifier(ACTION, answer_timeout_s=10.0))


if __name__ == "__main__":
    rospy.init_node("check_client_race")
    rostest.rosrun("shoring_task_planner", "check_client_race", CheckClientRaceTest)
