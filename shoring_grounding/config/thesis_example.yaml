# The world of the thesis's worked examples (4.3.1, 4.3.2): the tower area at (10, 2) in the
# world without rotation, the tower t1 at (3, 3) in its area turned by -pi/4, RoboCup Rescue
# blocks (0.10 x 0.60 x 0.10 m), the robot 0.9 m from the tower's centre. The thesis does not
# place the heap; here it is a row of slots 4 m west of the tower area.
frame: world
block_size_m: [0.10, 0.60, 0.10]   # width, length, height
blocks: [a, b, c, d, e]
areas:
  tower_area: {pose: [10.0, 2.0, 0.0], size_m: [6.0, 6.0]}
  heap_area: {pose: [2.0, 2.0, 0.0], size_m: [4.0, 4.0]}
tower:
  name: t1
  area: tower_area
  pose: [3.0, 3.0, -0.7853981633974483]   # -pi/4
  blocks_per_level: 2
  max_levels: 4
  robot_positions: 4
  standoff_m: 0.9
  robot_faces_tower: true
heap:
  name: h1
  area: heap_area
  pose: [2.0, 2.0, 0.0]
  slots:                  # block centres [x, y, yaw] in h1: one column, 0.8 m apart
    - [0.0, -1.6, 0.0]
    - [0.0, -0.8, 0.0]
    - [0.0, 0.0, 0.0]
    - [0.0, 0.8, 0.0]
    - [0.0, 1.6, 0.0]
  grab_positions: 2
  standoff_m: 0.8
gripper:
  grasp_height_offset_m: 0.0
