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


def wait_for_result(client, timeout_s, now=None, slice_s=0.2):
    """True once the goal sent last by ``client`` is done, False after ``timeout_s`` (ROS time).

    SimpleActionClient.send_goal() assigns its goal handle only after the goal is published.
    When the server answers at once, the result can arrive before that assignment; the
    client's transition callback then sees a goal handle it is "not tracking", drops the
    DONE transition, and wait_for_result() waits for the whole timeout although the result
    is there. So wait in short slices and also look at the goal handle's own state, which
    the result message sets whatever the callback did.
    """
    now = now or rospy.get_time
    deadline = now() + timeout_s
    while True:
        remaining = deadline - now()
        # Below a microsecond a Duration rounds to zero, which would wait for ever.
        if remaining < 1e-6 or rospy.is_shutdown():
            return False
        if client.wait_for_result(rospy.Duration(min(slice_s, remaining))):
            return True
        handle = getattr(client, "gh", None)
        if handle is not None and handle.get_comm_state() == CommState.DONE:
            return True
