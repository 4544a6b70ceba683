"""STRIPS task planner of the shoring robot (ROS-free library)."""
