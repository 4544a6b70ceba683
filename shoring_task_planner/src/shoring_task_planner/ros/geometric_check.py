"""The ROS geometric check as a planner verifier: one GeometricCheck goal per candidate action."""

import threading

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from shoring_common.ros.action_client import wait_for_result, wait_until_connected
from shoring_common.ros.conversions import action_to_msg, state_to_msg
from shoring_common.terms import format_term

from shoring_msgs.msg import GeometricCheckAction, GeometricCheckGoal

from ..search import Verdict

_STATUS_NAMES = {
    value: name
    for name, value in vars(GoalStatus).items()
    if name.isupper() and isinstance(value, int)
}


class GeometricCheckUnavailable(RuntimeError):
    """The geometric check could not judge an action: its server did not come up, died, did
    not answer in time (frozen), or aborted the check (a planner it needs is missing, the action
    cannot be grounded). Never an infeasible action: planning ends with this cause."""


class GeometricCheckVerifier:
    """Callable (state, action) -> Verdict backed by a shoring_msgs/GeometricCheck server.

    Goals are sent one at a time (a lock serialises callers); ``execute`` is always
    false: the planner only asks whether an action is feasible.
    """

    def __init__(self, action_name, answer_timeout_s=30.0, fault_retry_s=0.0, client=None):
        """``fault_retry_s`` > 0: on a fault, wait for the server and ask again until that long
        has passed since the first try, then raise; 0: raise at once. ``client``: a
        SimpleActionClient of ``action_name`` to use (tests); None: one of its own."""
        self.action_name = action_name
        self.answer_timeout_s = answer_timeout_s
        self.fault_retry_s = fault_retry_s
        self._client = client or actionlib.SimpleActionClient(action_name, GeometricCheckAction)
        self._lock = threading.Lock()

    def wait_for_server(self, timeout_s):
        if not wait_until_connected(self._client, timeout_s):
            raise GeometricCheckUnavailable(
                f"geometric check server {self.action_name} is not available "
                f"(waited {timeout_s:g} s)"
            )

    def __call__(self, state, action):
        deadline = rospy.get_time() + self.fault_retry_s
        while True:
            try:
                return self._ask(state, action)
            except GeometricCheckUnavailable as fault:
                remaining = deadline - rospy.get_time()
                if remaining <= 0 or rospy.is_shutdown():
                    raise
                rospy.logwarn(
                    "planner: %s; asking again for another %.1f s (~fault_retry_s)",
                    fault,
                    remaining,
                )
                wait_until_connected(self._client, min(remaining, 1.0))
                rospy.sleep(min(remaining, 1.0))

    def _ask(self, state, action):
        goal = GeometricCheckGoal(
            state=state_to_msg(state), action=action_to_msg(action), execute=False
        )
        with self._lock:
            self._client.send_goal(goal)
            if not wait_for_result(self._client, self.answer_timeout_s):
                self._client.cancel_goal()
                raise GeometricCheckUnavailable(
                    f"geometric check server {self.action_name} gave no answer within "
                    f"{self.answer_timeout_s:g} s for {format_term(action)}"
                )
            status = self._client.get_state()
            result = self._client.get_result()
        if status == GoalStatus.SUCCEEDED and result is not None:
            return Verdict(result.feasible, result.reason, result.cost)
        if status == GoalStatus.ABORTED:
            # A server judges an action infeasible by succeeding with feasible = false; an abort
            # means it could not judge (a planner it needs is missing, the action cannot be
            # grounded): a fault, never taken for a geometric "no".
            reason = (result.reason if result is not None else "") or "no reason given"
            raise GeometricCheckUnavailable(
                f"geometric check server {self.action_name} aborted the check of "
                f"{format_term(action)}: {reason}"
            )
        raise GeometricCheckUnavailable(
            f"geometric check server {self.action_name} did not judge {format_term(action)}: "
            f"goal {_STATUS_NAMES.get(status, status)} ({self._client.get_goal_status_text()!r})"
        )
