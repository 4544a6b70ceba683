<?xml version="1.0"?>
<package format="3">
  <name>shoring_arm</name>
  <version>0.0.0</version>
  <description>
    Arm motion planning for pick and place (C++).
    Placeholder: nothing is built yet.
  </description>
  <maintainer email="shoring@example.org">Shoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
</package>
