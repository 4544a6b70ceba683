"""ROS wrappers of the shoring_sim library (the node)."""
