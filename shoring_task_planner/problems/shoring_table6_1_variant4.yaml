# Thesis table 6.1, variant 4: a shoring tower of height 2 from a, b, c, d with 2 grab position(s) per block.
name: shoring_table6_1_variant4
domain: shoring
tower:
  blocks: [a, b, c, d]
  height: 2
  blocks_per_level: 2
  robot_positions: 4
  grab_positions: 2
  robot_start: position(tower,n,1)
length_bound: auto  # 4N + N/k = 18
