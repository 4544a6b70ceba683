<?xml version="1.0"?>
<package format="3">
  <name>shoring_common</name>
  <version>0.1.0</version>
  <description>
    The few C++ helpers the shoring packages share: one logging facade (a default sink that
    prints warnings and errors to stderr, and a header-only bridge to rosout for nodes) and the
    CAN bus URI (socketcan:, virtual:, udp:PORT/NAME, replay:PATH), parsed once. The library
    is free of ROS.
  </description>
  <maintainer email="shoring@example.org">Shoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <test_depend>rosconsole</test_depend>
</package>
