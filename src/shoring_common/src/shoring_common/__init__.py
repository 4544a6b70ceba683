"""Python pieces the shoring packages share.

- :mod:`shoring_common.yamldoc`: YAML documents read with line numbers, strict checks of
  keys and numbers, and errors that name file, line and key;
- :mod:`shoring_common.terms`: Prolog-style ground atoms and patterns and their text form;
- :mod:`shoring_common.ros`: atoms, actions and states as shoring_msgs messages, and a wait
  for an action server that is sure to receive the next goal (the only rospy user here).

Everything outside ``shoring_common.ros`` runs without ROS.
"""
