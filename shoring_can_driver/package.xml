<?xml version="1.0"?>
<package format="3">
  <name>shoring_can_driver</name>
  <version>0.1.0</version>
  <description>
    CAN and CANopen drivers of the shoring robot, testable without hardware: a transport
    interface (SocketCAN, in-process virtual bus, loopback UDP bus, candump log replay and
    recording), a CiA 301
    master (NMT, SDO, PDO, SYNC, heartbeat, EMCY), the CiA 402 drive profile, the Schunk WSG
    gripper protocol, the differential drive of the base, simulators of these devices, and the
    arm_driver, gripper_driver, base_driver and device_simulator nodes.
  </description>
  <maintainer email="shoring@example.org">Shoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>actionlib</depend>
  <depend>diagnostic_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>sensor_msgs</depend>
  <depend>shoring_common</depend>
  <depend>shoring_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2_ros</depend>
  <depend>trajectory_msgs</depend>
  <depend>yaml-cpp</depend>
  <depend>urdfdom</depend>
  <exec_depend>shoring_description</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>actionlib</test_depend>
</package>
