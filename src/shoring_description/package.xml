<?xml version="1.0"?>
<package format="3">
  <name>shoring_description</name>
  <version>0.1.0</version>
  <description>
    URDF of the shoring robot: Roboterwerk Forbot base with six wheels, Schunk LWA4P arm,
    Schunk WSG 50 gripper with the tool frame gripper_tcp, SICK LMS100 laser scanner.
  </description>
  <maintainer email="shoring@example.org">Shoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <exec_depend>robot_state_publisher</exec_depend>

  <test_depend>liburdfdom-tools</test_depend>
  <test_depend>roslaunch</test_depend>
</package>
