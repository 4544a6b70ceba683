# A Jenga tower (thesis figure 4.4, right): three blocks per level, six positions around it.
name: jenga_two_levels
domain: shoring
tower:
  blocks: [a, b, c, d, e, f]
  height: 2
  blocks_per_level: 3
  robot_positions: 6
  grab_positions: 1
length_bound: auto  # 4N + N/k = 26
