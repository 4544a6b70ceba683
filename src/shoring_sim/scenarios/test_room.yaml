# The robot at robot position mpos_a_1 of test_room_world.yaml: facing heap block a 0.8 m ahead
# (rostest arm_gripper.test grasps a, lifts it and puts it on block b).
map: ../maps/willow-full.yaml
world: test_room_world.yaml
robot_start: {x: 22.3, y: 11.0, yaw: 3.141592653589793}
initial_state:
  heap: [a, b, c, d]
