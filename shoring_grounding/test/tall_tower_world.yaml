# The room of dispatch_room.yaml with a tower of up to eight levels and eight robot positions
# 0.9 m from it (the reach table's geometry): 14 blocks, enough for six full levels, one held
# and one on the heap. Heap slots in a row 0.25 m apart. For the dispatcher's rostest of the
# arm at a moveTo's goal (test/dispatcher.test).
frame: map
block_size_m: [0.10, 0.60, 0.10]   # width, length, height
blocks: [a, b, c, d, e, f, g, h, i, j, k, l, m, n]
areas:
  tower_area: {pose: [10.0, 8.0, 0.0], size_m: [4.0, 4.0]}
  heap_area: {pose: [4.0, 8.0, 0.0], size_m: [4.0, 4.0]}
tower:
  name: t1
  area: tower_area
  pose: [2.0, 2.0, 0.0]
  blocks_per_level: 2
  max_levels: 8
  robot_positions: 8
  standoff_m: 0.9
  robot_faces_tower: true
heap:
  name: h1
  area: heap_area
  pose: [2.0, 2.0, 0.0]
  slots:                  # block centres [x, y, yaw] in h1
    - [-1.625, 0.0, 0.0]
    - [-1.375, 0.0, 0.0]
    - [-1.125, 0.0, 0.0]
    - [-0.875, 0.0, 0.0]
    - [-0.625, 0.0, 0.0]
    - [-0.375, 0.0, 0.0]
    - [-0.125, 0.0, 0.0]
    - [0.125, 0.0, 0.0]
    - [0.375, 0.0, 0.0]
    - [0.625, 0.0, 0.0]
    - [0.875, 0.0, 0.0]
    - [1.125, 0.0, 0.0]
    - [1.375, 0.0, 0.0]
    - [1.625, 0.0, 0.0]
  grab_positions: 2
  standoff_m: 0.8
gripper:
  grasp_height_offset_m: 0.0
