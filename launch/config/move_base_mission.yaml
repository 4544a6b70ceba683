# Loaded after shoring_nav's move_base_params.yaml in sim.launch: what the mission needs beyond
# it. The arm planner picks a block on the floor only with the block 0.80-0.88 m ahead (and
# places level 1 at 0.70-0.85 m), so the base must arrive within a few centimetres of the
# grounded robot position, not shoring_nav's 0.1 m.
DWAPlannerROS:
  xy_goal_tolerance: 0.03
  # 0.03 rad (1.7 degrees) moves a slot 0.84 m ahead by 2.5 cm sideways; 0.08 rad moved it by
  # 6.7 cm, and at a diagonal tower position (the obstacle fault's eight positions) that put
  # the slot out of the arm's reach.
  yaw_goal_tolerance: 0.03
  # The last 0.7 m: shoring_nav's pose controller drives to the goal position and heading (the
  # rollout scoring alone circled goals beside the tower and heap until move_base gave up),
  # and once within 3 cm only the heading is corrected. It must reach beyond the start of the
  # 0.5 m straight run (goal_approach_distance, passed within 0.15 m): at 0.5 m a base that
  # passed the run's start a few centimetres out was left to the rollouts, which backed and
  # turned it onto a diagonal tower position sideways, where it cannot turn (the obstacle
  # fault; shoring_nav's gtest DiagonalTowerPosition).
  final_approach_distance: 0.7
  latch_xy_goal_tolerance: true
  # The simulator runs several times faster than real time, so a command reaches the base
  # 0.1-0.2 s of its time late. The turn to the goal's heading at 0.4-0.7 rad/s then overshot
  # the 0.03 rad tolerance, back and forth, until the oscillation timeout (about one diagonal
  # move in nine); it now brakes as a base 0.2 s late must (shoring_nav's gtest
  # DiagonalTowerPosition.TheBaseArrivesWithItsCommandsDelayed, 0.1 and 0.2 s).
  command_latency_s: 0.2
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

# The global path keeps the base where it can turn: beyond the footprint's inscribed radius
# (0.37 m) shoring_nav's 0.55 m inflation let the path pass the tower's and the crate's corners
# at 0.4 m, but the footprint's corners reach 0.62 m (circumscribed radius): there the base
# could neither turn round the corner nor follow the path, and stood wedged until the
# recoveries gave up. Inflated to 1.0 m with a gentler slope, the path passes corners at
# 0.7-0.9 m wherever there is room. The local costmap keeps 0.55 m: the local planner checks
# the footprint itself and the inflation only scores its trajectories.
global_costmap:
  inflation_layer:
    inflation_radius: 1.0
    cost_scaling_factor: 3.0

# Recovery for a base wedged all the same (shoring_nav's back-out, before each rotation): it
# backs out 0.4 m the way it came, while the footprint 0.1 m behind it is clear of lethal
# cells, and the new plan starts where it can turn.
backout_distance_m: 0.4
backout_speed_mps: 0.1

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
