<!-- The real robot (thesis 1.2, 5.4.1, 5.6): shoring_can_driver's arm_driver and gripper_driver
     on the arm's CAN bus and base_driver on the base's, the SICK LMS100 (shoring_lms100) at the
     front, robot_state_publisher with shoring_description, and above them the same planning
     stack as sim.launch with the same parameter files: map_server, localization, move_base,
     arm_planner, world_model, dispatcher, planner, and the executor (run_mission:=true).

     roslaunch shoring_bringup robot.launch laser_host:=192.168.0.1
         [arm_bus:=socketcan:can0] [base_bus:=socketcan:can1] [laser_port:=2111]
         [map_file:=...] [initial_x:= initial_y:= initial_yaw:=] [run_mission:=true]
         [robot_address:=...] [operator_address:=...] [planning_machine:=robot|operator]
         [rviz:=true] [record:=true bag_prefix:=...]

     laser_host has no default: the scanner's factory address is 192.168.0.1 (port 2111; give
     the robot's Ethernet port an address in 192.168.0.0/24). Every address defaults to
     loopback; launch/README.md (robot.launch) says how to open it up to two computers: the
     drivers run on machine "robot", the planning stack and rviz on machine
     $(arg planning_machine) ("robot" or "operator"). -->
<launch>
  <!-- the devices -->
  <arg name="arm_bus" default="socketcan:can0" doc="the bus of the arm's six drives (nodes 3-8)" />
  <arg name="gripper_bus" default="$(arg arm_bus)" doc="the WSG gripper, on the arm's bus" />
  <arg name="base_bus" default="socketcan:can1" doc="the base's two drives, on a bus of their own" />
  <arg name="laser_host" doc="the LMS100's address (factory setting 192.168.0.1); no default" />
  <arg name="laser_port" default="2111" />
  <arg name="auto_init" default="true" doc="the drivers boot and enable their drives on start" />
  <arg name="heartbeat_timeout_factor" default="" doc="empty: the bus configurations' (3)" />

  <!-- the mission -->
  <arg name="map_file" default="$(find shoring_bringup)/config/willow_simple.yaml" />
  <arg name="world_file" default="$(find shoring_bringup)/config/mission_world.yaml" />
  <arg name="problem_file" default="$(find shoring_task_planner)/problems/shoring_table6_1_variant4.yaml" />
  <arg name="initial_x" default="29.0" doc="where localization starts (m, map)" />
  <arg name="initial_y" default="18.0" />
  <arg name="initial_yaw" default="3.141592653589793" />
  <arg name="run_mission" default="false" doc="true: the executor runs the plan on the robot" />
  <arg name="rviz" default="false" />
  <arg name="record" default="false" doc="record.launch: a bag of the mission" />
  <arg name="bag_prefix" default="$(optenv ROS_HOME /tmp)/robot_mission" />

  <!-- two computers: drivers on "robot", planning on $(arg planning_machine) -->
  <arg name="robot_address" default="127.0.0.1" doc="the robot computer (its ROS_IP)" />
  <arg name="operator_address" default="127.0.0.1" doc="the operator's station (its ROS_IP)" />
  <arg name="planning_machine" default="robot" doc="robot | operator" />
  <arg name="env_loader" default="$(find shoring_bringup)/../.catkin_ws/devel/env.sh"
       doc="the script that sources the workspace on a remote machine" />
  <machine name="robot" address="$(arg robot_address)" env-loader="$(arg env_loader)" />
  <machine name="operator" address="$(arg operator_address)" env-loader="$(arg env_loader)" />

  <param name="/use_sim_time" value="false" />
  <param name="robot_description" textfile="$(find shoring_description)/urdf/shoring_robot.urdf" />

  <!-- drivers: the robot's computer -->
  <node machine="robot" pkg="shoring_can_driver" type="arm_driver" name="arm_driver" output="screen">
    <param name="bus" value="$(arg arm_bus)" />
    <param name="auto_init" value="$(arg auto_init)" />
    <param if="$(eval arg('heartbeat_timeout_factor') != '')" name="heartbeat_timeout_factor"
           value="$(arg heartbeat_timeout_factor)" type="double" />
  </node>
  <node machine="robot" pkg="shoring_can_driver" type="gripper_driver" name="gripper_driver" output="screen">
    <param name="bus" value="$(arg gripper_bus)" />
  </node>
  <node machine="robot" pkg="shoring_can_driver" type="base_driver" name="base_driver" output="screen">
    <param name="bus" value="$(arg base_bus)" />
    <param name="auto_init" value="$(arg auto_init)" />
    <param if="$(eval arg('heartbeat_timeout_factor') != '')" name="heartbeat_timeout_factor"
           value="$(arg heartbeat_timeout_factor)" type="double" />
  </node>
  <node machine="robot" pkg="shoring_lms100" type="lms100" name="lms100" output="screen">
    <rosparam command="load" file="$(find shoring_bringup)/config/robot_lms100.yaml" />
    <param name="host" value="$(arg laser_host)" />
    <param name="port" value="$(arg laser_port)" />
  </node>
  <node machine="robot" pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher" />

  <!-- navigation: shoring_nav's own parameter files, as in sim.launch -->
  <node machine="$(arg planning_machine)" pkg="shoring_nav" type="map_server" name="map_server" args="$(arg map_file)">
    <param name="frame_id" value="map" />
  </node>
  <node machine="$(arg planning_machine)" pkg="shoring_nav" type="localization" name="localization" output="log">
    <rosparam file="$(find shoring_nav)/config/localization_params.yaml" command="load" />
    <param name="initial_pose_x" value="$(arg initial_x)" />
    <param name="initial_pose_y" value="$(arg initial_y)" />
    <param name="initial_pose_a" value="$(arg initial_yaw)" />
  </node>
  <node machine="$(arg planning_machine)" pkg="shoring_nav" type="move_base" name="move_base" output="log">
    <rosparam file="$(find shoring_nav)/config/move_base_params.yaml" command="load" />
    <rosparam command="load" file="$(find shoring_bringup)/config/move_base_mission.yaml" />
  </node>

  <!-- arm planning, grounding, planner, executor: the same files as sim.launch -->
  <node machine="$(arg planning_machine)" pkg="shoring_arm" type="arm_planner" name="arm_planner" output="log">
    <rosparam command="load" file="$(find shoring_arm)/config/arm_planner.yaml" />
  </node>
  <node machine="$(arg planning_machine)" pkg="shoring_grounding" type="world_model" name="world_model" output="log">
    <param name="world_file" value="$(arg world_file)" />
  </node>
  <node machine="$(arg planning_machine)" pkg="shoring_grounding" type="dispatcher" name="dispatcher" output="log">
    <rosparam command="load" file="$(find shoring_bringup)/config/dispatcher.yaml" />
    <param name="world_file" value="$(arg world_file)" />
  </node>
  <node machine="$(arg planning_machine)" pkg="shoring_task_planner" type="planner_node" name="planner" output="screen">
    <rosparam command="load" file="$(find shoring_bringup)/config/planner.yaml" />
    <param name="problem_file" value="$(arg problem_file)" />
  </node>
  <node if="$(arg run_mission)" machine="$(arg planning_machine)" pkg="shoring_grounding" type="executor" name="executor" output="screen">
    <rosparam command="load" file="$(find shoring_bringup)/config/executor.yaml" />
    <param name="world_file" value="$(arg world_file)" />
    <param name="problem_file" value="$(arg problem_file)" />
  </node>

  <include if="$(arg record)" file="$(find shoring_bringup)/record.launch">
    <arg name="bag_prefix" value="$(arg bag_prefix)" />
    <arg name="machine" value="$(arg planning_machine)" />
  </include>
  <node if="$(arg rviz)" machine="$(arg planning_machine)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find shoring_bringup)/rviz/sim.rviz" />
</launch>
