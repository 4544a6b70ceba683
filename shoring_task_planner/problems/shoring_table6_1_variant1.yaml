# Thesis table 6.1, variant 1: a shoring tower of height 1 from a, b with 1 grab position(s) per block.
name: shoring_table6_1_variant1
domain: shoring
tower:
  blocks: [a, b]
  height: 1
  blocks_per_level: 2
  robot_positions: 4
  grab_positions: 1
  robot_start: position(tower,n,1)
length_bound: auto  # 4N + N/k = 9
