# Environment 1 with a fault: block c slips out of the gripper on the way to the tower and falls
# to the floor. The heap holds a spare block e (launch/config/problem_spare_block.yaml): the
# executor counts c lost at the next observation, replans, and builds the tower with e.
# roslaunch shoring_bringup sim.launch env:=1_block_slip
map: package://shoring_bringup/config/willow_simple.yaml
world: package://shoring_bringup/config/mission_world.yaml
robot_start: {x: 29.0, y: 18.0, yaw: 3.141592653589793}
obstacles: []
initial_state:
  heap: [a, b, c, d, e]
faults:
  - {type: block_slip, block: c, after_grasp_s: 4.0}
