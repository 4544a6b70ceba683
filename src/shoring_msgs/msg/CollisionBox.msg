# A box in the arm planner's collision world: a block of the abstract state or an obstacle.
string id
geometry_msgs/PoseStamped pose   # pose of the box centre
geometry_msgs/Vector3 size_m     # edge lengths along the box's x, y, z, metres
