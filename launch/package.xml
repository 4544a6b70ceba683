<?xml version="1.0"?>
<package format="3">
  <name>shoring_bringup</name>
  <version>0.0.0</version>
  <description>
    System launch files and parameters of the shoring robot (world description, planner,
    grounding, navigation, arm, drivers or simulation).
  </description>
  <maintainer email="shoring@example.org">Shoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <exec_depend>roslaunch</exec_depend>
  <exec_depend>shoring_arm</exec_depend>
  <exec_depend>shoring_description</exec_depend>
  <exec_depend>shoring_grounding</exec_depend>
  <exec_depend>shoring_nav</exec_depend>
  <exec_depend>shoring_task_planner</exec_depend>
  <exec_depend>shoring_sim</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rviz</exec_depend>
  <test_depend>rostest</test_depend>
  <!-- robot.launch, record.launch, check_robot -->
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rospkg</exec_depend>
  <exec_depend>shoring_can_driver</exec_depend>
  <exec_depend>shoring_lms100</exec_depend>
  <test_depend>actionlib</test_depend>
  <test_depend>move_base_msgs</test_depend>
  <test_depend>shoring_common</test_depend>
  <test_depend>shoring_msgs</test_depend>
  <test_depend>tf2_ros</test_depend>
</package>
