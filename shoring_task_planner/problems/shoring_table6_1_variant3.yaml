# Thesis table 6.1, variant 3: a shoring tower of height 2 from a, b, c, d with 1 grab position(s) per block.
name: shoring_table6_1_variant3
domain: shoring
tower:
  blocks: [a, b, c, d]
  height: 2
  blocks_per_level: 2
  robot_positions: 4
  grab_positions: 1
  robot_start: position(tower,n,1)
length_bound: auto  # 4N + N/k = 18
