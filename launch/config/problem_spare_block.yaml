# The tower of thesis table 6.1 variant 4 (2 levels of 2 blocks) with a spare fifth block e on
# the heap: the block-slip scenario loses one and still finishes the tower.
name: mission_spare_block
domain: shoring
tower:
  blocks: [a, b, c, d, e]
  height: 2
  blocks_per_level: 2
  robot_positions: 4
  grab_positions: 2
  robot_start: position(tower,n,1)
length_bound: auto  # 4N + N/k with N = 4 placed blocks: 18
