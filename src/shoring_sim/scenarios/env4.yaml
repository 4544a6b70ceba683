# Mission environment 4 of thesis 6.2 on the simplified Willow map: both obstacles of environments 2 and 3.
# Tower t1 at (28.0, 18.0), heap h1 at (23.5, 18.0) (launch/config/mission_world.yaml); the
# robot starts at tower position 1, (29.0, 18.0), facing the tower.
# roslaunch shoring_bringup sim.launch env:=4
map: package://shoring_bringup/config/willow_simple.yaml
world: package://shoring_bringup/config/mission_world.yaml
robot_start: {x: 29.0, y: 18.0, yaw: 3.141592653589793}
obstacles:
  # figure 6.2: a crate between heap and tower, beside the tower; the base drives around it
  - {name: crate, x: 25.9, y: 18.0, yaw: 0.0, size_m: [0.4, 2.0, 0.6]}
  # figure 6.3: a low box on the floor under slot (East, 1) of level 1, where the first block
  # of the default tower would lie; the North blocks of a turned level 1 pass beside it
  - {name: floor_box, x: 28.25, y: 18.0, yaw: 0.0, size_m: [0.08, 0.2, 0.05]}
initial_state:
  heap: [a, b, c, d]
