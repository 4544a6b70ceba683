# Environment 1 with a fault: once the plan is published, a box appears at tower position 1,
# where the plan's first put stands. With eight robot positions around the tower
# (launch/config/mission_world_8.yaml) the move there fails or its check is rejected, and the
# executor replans from another position. The robot starts at position 5, opposite.
# roslaunch shoring_bringup sim.launch env:=1_obstacle
map: package://shoring_bringup/config/willow_simple.yaml
world: package://shoring_bringup/config/mission_world_8.yaml
robot_start: {x: 27.0, y: 18.0, yaw: 0.0}
obstacles: []
initial_state:
  heap: [a, b, c, d]
faults:
  - {type: obstacle_appears, trigger_topic: /planner/plan, name: box, x: 29.0, y: 18.0, yaw: 0.0, size_m: [0.3, 0.3, 0.6]}
