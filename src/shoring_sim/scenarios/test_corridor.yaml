# The corridor of the Willow map along y = 5.75 m: a 0.4 m box 2.0 m ahead of the laser
# (laser at x = 3.43 m, box face at x = 5.43 m). rostest base_laser.test.
map: ../maps/willow-full.yaml
world: test_room_world.yaml
robot_start: {x: 3.0, y: 5.75, yaw: 0.0}
obstacles:
  - {name: box_ahead, x: 5.63, y: 5.75, yaw: 0.0, size_m: [0.4, 0.4, 0.5]}
