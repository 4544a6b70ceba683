# test_room.yaml with one fault of each kind (rostest faults.test): the first trajectory goal
# aborts, block a slips 4 s after it was grasped, a box appears 1.0 m ahead of the laser on the
# first message on /sim_test/trigger.
map: ../maps/willow-full.yaml
world: test_room_world.yaml
robot_start: {x: 22.3, y: 11.0, yaw: 3.141592653589793}
faults:
  - {type: arm_goal_fails, goal_index: 1}
  - {type: block_slip, block: a, after_grasp_s: 4.0}
  - {type: obstacle_appears, trigger_topic: /sim_test/trigger, name: box,
     x: 20.77, y: 11.0, yaw: 0.0, size_m: [0.2, 0.4, 0.5]}
