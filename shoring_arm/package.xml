<?xml version="1.0"?>
<package format="3">
  <name>shoring_arm</name>
  <version>0.1.0</version>
  <description>
    Pick-and-place planning for the shoring robot's Schunk LWA4P (C++): kinematics from the
    URDF (KDL, analytic inverse kinematics), an FCL collision world with an OctoMap octree,
    OMPL joint-space planning, pick and place with named failures; the arm_planner node and
    the plan_query CLI.
  </description>
  <maintainer email="shoring@example.org">Shoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>eigen</depend>
  <depend>fcl</depend>
  <depend>geometry_msgs</depend>
  <depend>octomap</depend>
  <depend>ompl</depend>
  <depend>orocos_kdl</depend>
  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>sensor_msgs</depend>
  <depend>shoring_common</depend>
  <depend>shoring_description</depend>
  <depend>shoring_msgs</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>trajectory_msgs</depend>
  <depend>urdfdom</depend>
  <depend>yaml-cpp</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>visualization_msgs</depend>
  <!-- scripts/reach_table -->
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>roslaunch</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>kdl_parser</test_depend>
  <test_depend>shoring_can_driver</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>diagnostic_msgs</test_depend>
  <!-- reach_table's test reads its tables with the task planner's reader. -->
  <test_depend>shoring_task_planner</test_depend>
  <test_depend>python3-numpy</test_depend>
</package>
