"""A planner SearchResult as shoring_msgs/Plan (no rospy calls)."""

from shoring_common.ros.conversions import action_to_msg
from shoring_common.terms import format_term

from shoring_msgs.msg import Plan


def result_to_plan_msg(result, verifier_name, stamp=None, verifier_calls=None):
    """A SearchResult as shoring_msgs/Plan; ``verifier_calls`` defaults to every check."""
    msg = Plan()
    if stamp is not None:
        msg.header.stamp = stamp
    msg.found = result.found
    msg.actions = [action_to_msg(a) for a in result.plan]
    msg.action_strings = [format_term(a) for a in result.plan]
    msg.length = len(result.plan)
    msg.length_bound = -1 if result.length_bound is None else result.length_bound
    msg.planning_steps = result.planning_steps
    msg.geometric_checks = result.geometric_checks
    msg.verifier_calls = result.geometric_checks if verifier_calls is None else verifier_calls
    msg.seconds = result.seconds
    msg.search = result.search
    msg.optimizations = list(result.options.names())
    msg.verifier = verifier_name
    msg.message = result.message
    return msg
