"""The ROS layer of the planner: message conversions and the planner node.

Only this sub-package imports rospy and ROS messages; the planning library
around it (terms, strips, search, domains) runs without ROS.
"""
