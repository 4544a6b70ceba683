# Thesis table 6.1, variant 2: a shoring tower of height 1 from a, b with 2 grab position(s) per block.
name: shoring_table6_1_variant2
domain: shoring
tower:
  blocks: [a, b]
  height: 1
  blocks_per_level: 2
  robot_positions: 4
  grab_positions: 2
  robot_start: position(tower,n,1)
length_bound: auto  # 4N + N/k = 9
