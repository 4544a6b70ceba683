"""The ROS layer of the grounding: tf and marker messages, the world model node."""
