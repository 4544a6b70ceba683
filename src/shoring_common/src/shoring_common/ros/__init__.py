"""The ROS part of shoring_common: message conversions and an action-client helper."""
