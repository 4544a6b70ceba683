"""Waiting for an action server until a goal sent now is sure to arrive, and for its result."""

import rospy
from actionlib import CommState


def wait_until_connected(client, timeout_s):
    """True once ``client``'s server is up and subscribed to its goal topic.

    SimpleActionClient.wait_for_server() returns when the server's status messages arrive,
    which can be before the server's goal subscriber has connected to us: a goal sent in
    that gap is lost silently, and the caller waits for an answer that never comes. So also
    wait for the goal topic to have a subscriber.
    """
    deadline = rospy.Time.now() + rospy.Duration(timeout_s)
    if not client.wait_for_server(rospy.Duration(timeout_s)):
        return False
    goal_publisher = client.action_client.pub_goal
    while goal_publisher.get_num_connections() == 0:
        if rospy.Time.now() >= deadline or rospy.is_shutdown():
            return False
        rospy.sleep(0.01)
    return True


def wait_for_result(client, timeout_s, now=None, slice_s=0.02):
    """True once the goal sent last by ``client`` is done, False after ``timeout_s`` (ROS time).

    Only the goal handle's own state counts, never the simple client's ``simple_state``: that
    one flag is shared by all goals, and a late transition callback of the previous goal
    (it passed its "is this my goal" test just before send_goal() replaced the handle) sets
    it to DONE for the new goal, still PENDING: wait_for_result() then returns at once, and
    the caller reads a result that is not there (the planner's "goal PENDING" of a
    geometric check). The handle's state is also set when the server answers at once, before
    send_goal() assigns the handle, when the callback drops that DONE transition. Between
    looks, sleep on the client's done condition (woken by a real DONE) for ``slice_s`` wall
    seconds at most.
    """
    now = now or rospy.get_time
    deadline = now() + timeout_s
    handle = getattr(client, "gh", None)
    while True:
        if handle is not None and handle.get_comm_state() == CommState.DONE:
            return True
        remaining = deadline - now()
        if remaining < 1e-6 or rospy.is_shutdown():  # not a sub-microsecond wait
            return False
        with client.done_condition:
            client.done_condition.wait(min(slice_s, remaining))
