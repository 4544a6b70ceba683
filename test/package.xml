<?xml version="1.0"?>
<package format="3">
  <name>shoring_tests</name>
  <version>0.0.0</version>
  <description>
    System tests across the shoring packages (rostest launch files that start several nodes).
  </description>
  <maintainer email="shoring@example.org">Shoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <test_depend>python3-yaml</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosnode</test_depend>
  <test_depend>std_srvs</test_depend>
  <test_depend>shoring_can_driver</test_depend>
  <test_depend>shoring_description</test_depend>
  <test_depend>shoring_bringup</test_depend>
  <test_depend>shoring_grounding</test_depend>
  <test_depend>shoring_msgs</test_depend>
  <test_depend>shoring_sim</test_depend>
  <test_depend>shoring_nav</test_depend>
  <test_depend>shoring_arm</test_depend>
  <test_depend>tf2_ros</test_depend>
  <test_depend>shoring_task_planner</test_depend>
  <test_depend>shoring_sim</test_depend>
</package>
