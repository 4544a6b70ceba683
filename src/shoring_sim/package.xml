<?xml version="1.0"?>
<package format="3">
  <name>shoring_sim</name>
  <version>0.1.0</version>
  <description>
    The Bullet world (pybullet) that stands in for the shoring robot and its surroundings:
    walls from a map_server map, blocks of a shoring_grounding world, obstacles and faults from
    a scenario file, and the robot behind the real drivers' interfaces (cmd_vel, odom, scan,
    joint_states, arm_driver's follow_joint_trajectory, gripper_driver's services), with
    /clock, ground truth, block poses, settle and tower checks and rendered pictures.
  </description>
  <maintainer email="shoring@example.org">Shoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <exec_depend>actionlib</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>shoring_can_driver</exec_depend>
  <exec_depend>shoring_description</exec_depend>
  <exec_depend>shoring_grounding</exec_depend>
  <exec_depend>shoring_common</exec_depend>
  <exec_depend>shoring_lms100</exec_depend>
  <exec_depend>shoring_msgs</exec_depend>
  <exec_depend>shoring_task_planner</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>shoring_nav</test_depend>
</package>
