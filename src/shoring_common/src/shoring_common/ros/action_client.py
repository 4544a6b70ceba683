"""Waiting for an action server until a goal sent now is sure to arrive."""

import rospy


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
