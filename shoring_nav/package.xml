<?xml version="1.0"?>
<package format="3">
  <name>shoring_nav</name>
  <version>0.1.0</version>
  <description>
    Costmap navigation of the mobile base (C++): map_server-format maps, a layered costmap with
    costmap_2d's cost values, Dijkstra/A* global planner, dynamic-window local planner,
    recovery behaviours, particle-filter localization, and the nodes map_server, move_base,
    localization and a kinematic differential-drive simulator, plus the plan_path CLI.
  </description>
  <maintainer email="shoring@example.org">Shoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>actionlib</depend>
  <depend>geometry_msgs</depend>
  <depend>move_base_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>std_msgs</depend>
  <depend>yaml-cpp</depend>
  <depend>shoring_common</depend>

  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>actionlib</test_depend>
</package>
