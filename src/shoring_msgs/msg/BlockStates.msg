# Poses of the blocks of the world, e.g. shoring_sim's `sim/blocks`: the stand-in for perceiving
# them. names[i] is at poses[i] (block centre), in header.frame_id (`map` in the simulator).
Header header
string[] names
geometry_msgs/Pose[] poses
