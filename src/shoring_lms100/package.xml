<?xml version="1.0"?>
<package format="3">
  <name>shoring_lms100</name>
  <version>0.1.0</version>
  <description>
    Driver of the SICK LMS100 laser scanner (CoLa-A over TCP): a ROS-free C++ library (framing,
    login, scan configuration, continuous scan output, LMDscandata parser, TCP transport,
    reconnect), the lms100 node publishing sensor_msgs/LaserScan, and a simulated scanner on
    loopback that streams a pattern or a LaserScan topic.
  </description>
  <maintainer email="shoring@example.org">Shoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>diagnostic_msgs</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>shoring_common</depend>

  <exec_depend>rospy</exec_depend>
  <exec_depend>std_srvs</exec_depend>

  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
</package>
