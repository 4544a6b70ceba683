<?xml version="1.0"?>
<package format="3">
  <name>shoring_common</name>
  <version>0.1.0</version>
  <description>
    The helpers the shoring packages share. C++: one logging facade (a default sink that
    prints warnings and errors to stderr, and a header-only bridge to rosout for nodes) and the
    CAN bus URI (socketcan:, virtual:, udp:PORT/NAME, replay:PATH), parsed once; the library is
    free of ROS. Python (shoring_common): the strict YAML reader with line numbers, the term
    syntax of atoms and actions, and in shoring_common.ros the shoring_msgs conversions and an
    action-client helper.
  </description>
  <maintainer email="shoring@example.org">Shoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>shoring_msgs</exec_depend>

  <!-- Python unit tests run with pytest from the workspace's virtual environment. -->
  <test_depend>rosconsole</test_depend>
  <test_depend>roscpp</test_depend>
  <test_depend>rostest</test_depend>
</package>
