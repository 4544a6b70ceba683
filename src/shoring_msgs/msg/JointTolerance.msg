# Tolerance of one joint (control_msgs/JointTolerance semantics):
#   > 0  the tolerance (rad, rad/s, rad/s^2)
#   = 0  the controller's default
#   < 0  no check
string name
float64 position
float64 velocity
float64 acceleration
