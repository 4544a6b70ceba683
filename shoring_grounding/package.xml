<?xml version="1.0"?>
<package format="3">
  <name>shoring_grounding</name>
  <version>0.0.0</version>
  <description>
    Symbol grounding: tf2 tree of areas, tower and blocks, poses, geometric dispatcher.
    Placeholder: nothing is built yet.
  </description>
  <maintainer email="shoring@example.org">Shoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
</package>
