# Loaded after shoring_nav's move_base_params.yaml in sim.launch: what the mission needs beyond
# it. The arm planner picks a block on the floor only with the block 0.80-0.88 m ahead (and
# places level 1 at 0.70-0.85 m), so the base must arrive within a few centimetres of the
# grounded robot position, not shoring_nav's 0.1 m.
DWAPlannerROS:
  xy_goal_tolerance: 0.04
  yaw_goal_tolerance: 0.08
  # The last 0.5 m: shoring_nav's pose controller drives to the goal position and heading (the
  # rollout scoring alone circled goals beside the tower and heap until move_base gave up),
  # and once within 4 cm only the heading is corrected.
  final_approach_distance: 0.5
  latch_xy_goal_tolerance: true
  # Backwards at up to 0.1 m/s: at a tower position the block is 0.1 m ahead of the base and a
  # turn on the spot would sweep the footprint's corners through it.
  min_vel_x: -0.1

# The last centimetres to a goal are slow; shoring_nav's 10 s took them for oscillation and
# gave up beside heap and tower again and again.
oscillation_timeout: 30.0

# The robot's outline from shoring_description's URDF (the Forbot body 0.80 m x 0.50 m, the
# wheels reaching 0.42 m to the front and back and 0.35 m to the sides, the LMS100 to 0.48 m
# in front), with 2 cm to spare. shoring_nav's 0.70 m x 0.50 m footprint leaves wheels and
# laser outside it, and a turn beside the tower pushed a placed block aside.
footprint: [[0.50, 0.37], [-0.44, 0.37], [-0.44, -0.37], [0.50, -0.37]]

# A goal is reached once the base stands (shoring_nav's keys): the arm planner plans a pick or
# place from where the base is when move_base reports; a base still turning at 0.4 rad/s turns
# about 1.5 degrees more while it brakes, and the block lands turned by that much.
goal_stop_vel: 0.005
goal_stop_vel_theta: 0.005
# The global plan ends with a straight 0.5 m run along the goal's heading: the base arrives
# facing the tower or heap block, since a turn on the spot there would sweep the footprint's
# corners through the blocks. 0.8 m put the run's start beside the crate of environments 2 and
# 4 (heap position b,1), too close to turn there.
goal_approach_distance: 0.5
