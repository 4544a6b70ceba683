# The tower of thesis table 6.1 variant 4 with eight robot positions around the tower
# (mission_world_8.yaml); the robot starts at position 5, opposite position 1, where the
# obstacle scenario puts a new obstacle once the plan is published.
name: mission_eight_positions
domain: shoring
tower:
  blocks: [a, b, c, d]
  height: 2
  blocks_per_level: 2
  robot_positions: 8
  grab_positions: 2
  robot_start: position(tower,n,5)
length_bound: auto  # 18
