<?xml version="1.0"?>
<package format="3">
  <name>shoring_task_planner</name>
  <version>0.1.0</version>
  <description>
    STRIPS task planner of the shoring robot: the blocks-and-tower domain, search
    strategies, search optimizations, a command-line planner and a planner node that asks the
    geometric layer (shoring_msgs/GeometricCheck) whether candidate actions are feasible.
  </description>
  <maintainer email="shoring@example.org">Shoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <!-- The LM-cut extension module (src_cpp/) is built against Python's headers. -->
  <build_depend>python3-dev</build_depend>

  <exec_depend>actionlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>shoring_common</exec_depend>
  <exec_depend>shoring_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>

  <!-- Unit tests run with pytest from the workspace's virtual environment (deps/requirements.txt). -->
  <test_depend>rostest</test_depend>
</package>
