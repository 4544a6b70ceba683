# Mission environment 1 of thesis 6.2 on the simplified Willow map: simple: heap, tower and the robot in a cleared room.
# Tower t1 at (28.0, 18.0), heap h1 at (23.5, 18.0) (launch/config/mission_world.yaml); the
# robot starts at tower position 1, (29.0, 18.0), facing the tower.
# roslaunch shoring_bringup sim.launch env:=1
map: package://shoring_bringup/config/willow_simple.yaml
world: package://shoring_bringup/config/mission_world.yaml
robot_start: {x: 29.0, y: 18.0, yaw: 3.141592653589793}
obstacles: []
initial_state:
  heap: [a, b, c, d]
