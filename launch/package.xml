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
</package>
