# One block as a tower check found it (shoring_sim's ~check_tower and ~settle).
string name
geometry_msgs/Pose pose   # where the block rests, block centre, in the simulator's `map` frame
float64 distance_m        # centre distance to the expected pose; NaN when none was given
float64 yaw_error_rad     # yaw error about z, modulo pi (a block is symmetric); NaN without one
float64 tilt_rad          # angle between the block's z axis and the vertical
bool fell                 # tilted over, or off its expected place beyond the tolerance
