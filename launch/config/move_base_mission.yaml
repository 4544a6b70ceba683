# Loaded after shoring_nav's move_base_params.yaml in sim.launch: what the mission needs beyond
# it. The arm planner picks a block on the floor only with the block 0.80-0.88 m ahead (and
# places level 1 at 0.70-0.85 m), so the base must arrive within a few centimetres of the
# grounded robot position, not shoring_nav's 0.1 m.
DWAPlannerROS:
  xy_goal_tolerance: 0.03
  yaw_goal_tolerance: 0.05
