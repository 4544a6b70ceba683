# The corridor of the Willow map, free: move_base drives the robot from (3.0, 5.75) to
# (8.0, 5.75). rostest navigation.test.
map: ../maps/willow-full.yaml
world: test_room_world.yaml
robot_start: {x: 3.0, y: 5.75, yaw: 0.0}
