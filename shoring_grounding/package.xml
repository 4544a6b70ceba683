<?xml version="1.0"?>
<package format="3">
  <name>shoring_grounding</name>
  <version>0.1.0</version>
  <description>
    Symbol grounding of the shoring robot (thesis 4.3): the world description, the tf2 tree
    world -> areas -> tower/heap -> block slots and robot positions, block, base and
    end-effector poses of abstract positions and the inverse, the world_model node, the
    geometric dispatcher (the GeometricCheck server of thesis 5.3, asking shoring_nav and
    shoring_arm), and the pose and draw_world tools.
  </description>
  <maintainer email="shoring@example.org">Shoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <exec_depend>actionlib</exec_depend>
  <exec_depend>actionlib_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>move_base_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>shoring_common</exec_depend>
  <exec_depend>shoring_msgs</exec_depend>
  <exec_depend>shoring_task_planner</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>shoring_arm</test_depend>
  <test_depend>shoring_description</test_depend>
  <test_depend>shoring_nav</test_depend>
</package>
