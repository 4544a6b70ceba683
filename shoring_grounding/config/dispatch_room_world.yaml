# A world for the dispatcher in the room of dispatch_room.yaml (20 m x 20 m, map origin at
# its corner). The fixed frame is `map`, move_base's global frame, so grounded poses are map
# poses without a transform. Tower t1 at (12, 10), heap h1 at (6, 10): both in free space.
# Robot position 2 at heap block c, (5.2, 10.5), stands inside the map's pillar on purpose:
# the dispatcher must find no path there.
frame: map
block_size_m: [0.10, 0.60, 0.10]   # width, length, height
blocks: [a, b, c, d]
areas:
  tower_area: {pose: [10.0, 8.0, 0.0], size_m: [4.0, 4.0]}
  heap_area: {pose: [4.0, 8.0, 0.0], size_m: [4.0, 4.0]}
tower:
  name: t1
  area: tower_area
  pose: [2.0, 2.0, 0.0]
  blocks_per_level: 2
  max_levels: 4
  robot_positions: 4
  standoff_m: 0.9
  robot_faces_tower: true
heap:
  name: h1
  area: heap_area
  pose: [2.0, 2.0, 0.0]
  slots:                  # block centres [x, y, yaw] in h1: one column, 1 m apart
    - [0.0, -1.5, 0.0]
    - [0.0, -0.5, 0.0]
    - [0.0, 0.5, 0.0]
    - [0.0, 1.5, 0.0]
  grab_positions: 2
  standoff_m: 0.8
gripper:
  grasp_height_offset_m: 0.0
