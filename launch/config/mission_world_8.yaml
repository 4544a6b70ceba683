# mission_world.yaml with eight robot positions around the tower (every 45 degrees), for the
# obstacle scenario: a slot can be placed from more than one position. The world of the mission environments (thesis 6.2) in the cleared room of willow_simple.yaml
# (x 21.2-31.0 m, y 14.6-21.2 m). The fixed frame is `map`, move_base's global frame, so grounded
# poses are map poses. Tower t1 at (28.0, 18.0); heap h1 at (23.5, 18.0) with five slots one
# metre apart (four blocks for the tower and the spare e of the block-slip scenario).
frame: map
block_size_m: [0.10, 0.60, 0.10]   # width, length, height
blocks: [a, b, c, d, e]
areas:
  tower_area: {pose: [26.0, 15.5, 0.0], size_m: [4.5, 5.0]}
  heap_area: {pose: [22.0, 15.0, 0.0], size_m: [3.0, 6.0]}
tower:
  name: t1
  area: tower_area
  pose: [2.0, 2.5, 0.0]
  blocks_per_level: 2
  max_levels: 4
  robot_positions: 8
  standoff_m: 1.0
  robot_faces_tower: true
heap:
  name: h1
  area: heap_area
  pose: [1.5, 3.0, 0.0]
  slots:                  # block centres [x, y, yaw] in h1: one column along y, 1 m apart
    - [0.0, -2.0, 0.0]
    - [0.0, -1.0, 0.0]
    - [0.0, 0.0, 0.0]
    - [0.0, 1.0, 0.0]
    - [0.0, 2.0, 0.0]
  grab_positions: 2
  standoff_m: 0.84
gripper:
  grasp_height_offset_m: 0.0
