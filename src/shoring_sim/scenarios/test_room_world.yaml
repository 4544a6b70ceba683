# A world in the open room of the Willow map at x 20.5-25.2 m, y 9.8-12.7 m (frame map, the
# simulator's fixed frame). Heap slot 1 (block a) lies 0.8 m ahead of robot position mpos_a_1,
# across the robot; heap slot 2 (block b) lies 0.3 m ahead and 0.5 m to the left of that
# position, turned by 90 degrees: the arm reaches both from one base pose (turning joint 1).
frame: map
block_size_m: [0.10, 0.60, 0.10]
blocks: [a, b, c, d]
areas:
  heap_area: {pose: [20.6, 9.8, 0.0], size_m: [2.4, 2.9]}
  tower_area: {pose: [23.0, 9.8, 0.0], size_m: [2.2, 2.9]}
tower:
  name: t1
  area: tower_area
  pose: [1.1, 1.45, 0.0]
  blocks_per_level: 2
  max_levels: 4
  robot_positions: 4
  standoff_m: 0.9
  robot_faces_tower: true
heap:
  name: h1
  area: heap_area
  pose: [0.9, 1.2, 0.0]
  slots:
    - [0.0, 0.0, 0.0]
    - [0.5, -0.5, 1.5707963267948966]
    - [-0.4, 0.9, 0.0]
    - [0.2, 0.9, 0.0]
  grab_positions: 2
  standoff_m: 0.8
gripper:
  grasp_height_offset_m: 0.0
