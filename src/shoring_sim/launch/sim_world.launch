<!-- The Bullet world of a scenario with the robot of shoring_description's URDF behind the
     drivers' interfaces (cmd_vel, odom, scan, joint_states, arm_driver/..., gripper_driver/...),
     and robot_state_publisher for the links' tf. shoring_bringup's sim.launch includes it. -->
<launch>
  <arg name="scenario" default="$(find shoring_sim)/scenarios/test_room.yaml" />
  <arg name="real_time_factor" default="1.0" />
  <!-- direct: the simulator offers the arm and gripper interfaces itself. can (the CAN drivers
       in the loop) is not built yet: the node refuses it. -->
  <arg name="drivers" default="direct" />
  <arg name="use_sim_time" default="true" />
  <arg name="publish_map_odom" default="false" />
  <param name="/use_sim_time" value="$(arg use_sim_time)" />
  <param name="robot_description" textfile="$(find shoring_description)/urdf/shoring_robot.urdf" />
  <node pkg="shoring_sim" type="sim_node" name="shoring_sim" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)" />
    <param name="real_time_factor" value="$(arg real_time_factor)" />
    <param name="drivers" value="$(arg drivers)" />
    <param name="publish_map_odom" value="$(arg publish_map_odom)" />
  </node>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher" />
</launch>
