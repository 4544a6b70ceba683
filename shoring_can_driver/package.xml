<?xml version="1.0"?>
<package format="3">
  <name>shoring_can_driver</name>
  <version>0.0.0</version>
  <description>
    SocketCAN / CANopen drivers for arm joints, gripper and base motors (C++).
    Placeholder: nothing is built yet.
  </description>
  <maintainer email="shoring@example.org">Shoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
</package>
