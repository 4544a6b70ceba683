# Loaded after shoring_nav's move_base_params.yaml in sim.launch: what the mission needs beyond
# it. The arm planner picks a block on the floor only with the block 0.80-0.88 m ahead (and
# places level 1 at 0.70-0.85 m), so the base must arrive within a few centimetres of the
# grounded robot position, not shoring_nav's 0.1 m.
DWAPlannerROS:
  xy_goal_tolerance: 0.04
  yaw_goal_tolerance: 0.08

# The last centimetres to a goal are slow; shoring_nav's 10 s took them for oscillation and
# gave up beside heap and tower again and again.
oscillation_timeout: 30.0

# The robot's outline from shoring_description's URDF (the Forbot body 0.80 m x 0.50 m, the
# wheels reaching 0.42 m to the front and back and 0.35 m to the sides, the LMS100 to 0.48 m
# in front), with 2 cm to spare. shoring_nav's 0.70 m x 0.50 m footprint leaves wheels and
# laser outside it, and a turn beside the tower pushed a placed block aside.
footprint: [[0.50, 0.37], [-0.44, 0.37], [-0.44, -0.37], [0.50, -0.37]]
