<?xml version="1.0"?>
<package format="3">
  <name>shoring_msgs</name>
  <version>0.1.0</version>
  <description>
    Messages and actions shared by the shoring packages: the task planner's abstract
    states and actions, plans, and the GeometricCheck action between the task planner and
    the geometric dispatcher, and the FollowJointTrajectory action of the arm controllers.
  </description>
  <maintainer email="shoring@example.org">Shoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>actionlib_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>trajectory_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
