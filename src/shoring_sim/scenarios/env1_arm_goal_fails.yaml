# Environment 1 with a fault: the third arm trajectory goal (of the first pick's three
# segments, the lift) aborts once; the executor observes and replans (or retries).
# roslaunch shoring_bringup sim.launch env:=1_arm_goal_fails
map: package://shoring_bringup/config/willow_simple.yaml
world: package://shoring_bringup/config/mission_world.yaml
robot_start: {x: 29.0, y: 18.0, yaw: 3.141592653589793}
obstacles: []
initial_state:
  heap: [a, b, c, d]
faults:
  - {type: arm_goal_fails, goal_index: 3}
