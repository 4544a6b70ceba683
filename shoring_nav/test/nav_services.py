"""The map and make_plan of a running map_server and move_base, for the rostest scripts."""

import rospy
from nav_msgs.srv import GetMap, GetPlan


def map_and_make_plan(probe, timeout_s=30.0):
    """``(map, make_plan)`` once move_base has the latched map: ``probe(make_plan)`` (a plan
    that exists) returns poses, or ``timeout_s`` passed."""
    rospy.wait_for_service("/static_map", timeout=timeout_s)
    rospy.wait_for_service("/move_base/make_plan", timeout=timeout_s)
    grid = rospy.ServiceProxy("/static_map", GetMap)().map
    make_plan = rospy.ServiceProxy("/move_base/make_plan", GetPlan)
    deadline = rospy.Time.now() + rospy.Duration(timeout_s)
    while rospy.Time.now() < deadline and not probe(make_plan).poses:
        rospy.sleep(0.5)
    return grid, make_plan
