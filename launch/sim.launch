<!-- The whole mission in simulation (thesis 5.1, 6.2): shoring_sim's Bullet world with the
     robot, map_server, localization and move_base (shoring_nav), the arm planner (shoring_arm),
     world model, dispatcher and executor (shoring_grounding) and the planner
     (shoring_task_planner). The planner plans with every candidate checked by move_base and the
     arm planner; the executor runs the plan through the dispatcher (execute: true), observes
     sim/blocks and tf after each action, replans on a deviation, and checks the tower.

     roslaunch shoring_bringup sim.launch env:=1|2|3|4|1_block_slip|1_obstacle|1_arm_goal_fails
         [rviz:=true] [drivers:=direct|can] [record:=true bag:=PATH] [real_time_factor:=N]
         [report_file:=PATH] [headless_exit:=true]

     env 1-4 are the environments of thesis 6.2 (src/shoring_sim/scenarios/env*.yaml); the
     world, problem and the robot's start pose for localization follow from env (override with
     world_file:=, problem_file:=, initial_x:= ...). Every node's parameters are YAML files in
     config/ (shoring_nav's and shoring_arm's own files by reference). -->
<launch>
  <arg name="env" default="1" />
  <arg name="scenario" default="$(find shoring_sim)/scenarios/env$(arg env).yaml" />
  <arg name="world_file" default="$(eval find('shoring_bringup') + '/config/' + ('mission_world_8.yaml' if arg('env') == '1_obstacle' else 'mission_world.yaml'))" />
  <arg name="problem_file" default="$(eval (find('shoring_bringup') + '/config/problem_spare_block.yaml') if arg('env') == '1_block_slip' else (find('shoring_bringup') + '/config/problem_eight_positions.yaml') if arg('env') == '1_obstacle' else (find('shoring_task_planner') + '/problems/shoring_table6_1_variant4.yaml'))" />
  <arg name="map_file" default="$(find shoring_bringup)/config/willow_simple.yaml" />
  <!-- the scenario's robot_start, where localization starts -->
  <arg name="initial_x" default="$(eval 27.0 if arg('env') == '1_obstacle' else 29.0)" />
  <arg name="initial_y" default="18.0" />
  <arg name="initial_yaw" default="$(eval 0.0 if arg('env') == '1_obstacle' else 3.141592653589793)" />
  <arg name="drivers" default="direct" doc="direct | can" />
  <!-- The WSG fingers open to 110 mm on a 100 mm block: the arm must know where the robot
       stands to 5 mm. shoring_nav's particle filter does not give that (its first grasp in
       environment 1 pushed the block 12 cm off its slot), so by default the simulator
       publishes the true map -> odom; localization:=true runs the particle filter instead. -->
  <arg name="localization" default="false" doc="true: shoring_nav's particle filter publishes map -> odom; false: the simulator publishes the true map -> odom" />
  <arg name="real_time_factor" default="8.0" doc="simulated seconds per wall second; 0: as fast as possible" />
  <arg name="rviz" default="false" />
  <arg name="record" default="false" />
  <arg name="bag" default="$(optenv ROS_HOME /tmp)/mission.bag" />
  <arg name="report_file" default="" doc="the executor writes its JSON report here" />
  <arg name="headless_exit" default="false" doc="end the launch when the mission ends" />

  <param name="/use_sim_time" value="true" />

  <!-- the simulated world: robot, drivers' interfaces, blocks, /clock, robot_state_publisher -->
  <include file="$(find shoring_sim)/launch/sim_world.launch">
    <arg name="scenario" value="$(arg scenario)" />
    <arg name="real_time_factor" value="$(arg real_time_factor)" />
    <arg name="drivers" value="$(arg drivers)" />
    <arg name="use_sim_time" value="true" />
    <arg name="publish_map_odom" value="$(eval not localization)" />
    <!-- Every message goes to several nodes, most of them Python (the tf listeners of
         dispatcher and executor decode each tf message): rates a robot uses, in simulated
         time, so that a higher real-time factor costs no more than it must. Odometry and its
         tf at 25 Hz, with the scan (move_base's controller runs at 20 Hz). joint_states at
         25 Hz (the arm planner wants them younger than 0.5 s, the dispatcher the arm's latest
         position, robot_state_publisher one per link tf). The links' tf at 12.5 Hz, every
         other joint_states message: only base_link (odom's tf) and gripper_tcp (the
         executor, at the stamp of the block poses, with the arm standing) are looked up, and
         rviz draws the arm at 12.5 Hz of simulated time, 60-100 Hz of wall time at 5-8x;
         robot_state_publisher asks the master for ~tf_prefix (three calls) at each one. -->
    <arg name="odom_rate_hz" value="25.0" />
    <arg name="link_tf_rate_hz" value="12.5" />
    <arg name="joint_states_rate_hz" value="25.0" />
    <!-- /clock goes to every node (11 here): 20 Hz, one tick per cycle of move_base's 20 Hz
         controller timer (the fastest timer of the mission; world_model's block frames run at
         10 Hz, the costmaps' publishers at 1-2 Hz; the other nodes wait on messages, or in
         wall time). The stamps are whole 50 ms, so each tick is exactly one timer period.
         With drivers:=can the simulator's default (every physics step) stays: the CAN
         drivers' timers run on ROS time (the base driver publishes at 50 Hz). -->
    <arg name="clock_rate_hz" value="$(eval '20.0' if drivers == 'direct' else '')" />
  </include>

  <!-- navigation: shoring_nav's own parameter files -->
  <node pkg="shoring_nav" type="map_server" name="map_server" args="$(arg map_file)">
    <param name="frame_id" value="map" />
  </node>
  <node if="$(arg localization)" pkg="shoring_nav" type="localization" name="localization" output="log">
    <rosparam file="$(find shoring_nav)/config/localization_params.yaml" command="load" />
    <param name="initial_pose_x" value="$(arg initial_x)" />
    <param name="initial_pose_y" value="$(arg initial_y)" />
    <param name="initial_pose_a" value="$(arg initial_yaw)" />
  </node>
  <node pkg="shoring_nav" type="move_base" name="move_base" output="log">
    <rosparam file="$(find shoring_nav)/config/move_base_params.yaml" command="load" />
    <!-- the arm picks a block on the floor only from 0.80-0.88 m: arrive within 4 cm -->
    <rosparam command="load" file="$(find shoring_bringup)/config/move_base_mission.yaml" />
  </node>

  <!-- arm planning and execution: shoring_arm's own parameter file -->
  <node pkg="shoring_arm" type="arm_planner" name="arm_planner" output="log">
    <rosparam command="load" file="$(find shoring_arm)/config/arm_planner.yaml" />
  </node>

  <!-- grounding, dispatcher, planner, executor -->
  <node pkg="shoring_grounding" type="world_model" name="world_model" output="log">
    <param name="world_file" value="$(arg world_file)" />
  </node>
  <node pkg="shoring_grounding" type="dispatcher" name="dispatcher" output="log" required="true">
    <rosparam command="load" file="$(find shoring_bringup)/config/dispatcher.yaml" />
    <param name="world_file" value="$(arg world_file)" />
    <!-- the scenario's obstacles are the known environment beside the map -->
    <rosparam command="load" file="$(arg scenario)" ns="scenario" />
  </node>
  <node pkg="shoring_task_planner" type="planner_node" name="planner" output="screen">
    <rosparam command="load" file="$(find shoring_bringup)/config/planner.yaml" />
    <param name="problem_file" value="$(arg problem_file)" />
  </node>
  <node pkg="shoring_grounding" type="executor" name="executor" output="screen" required="$(arg headless_exit)">
    <rosparam command="load" file="$(find shoring_bringup)/config/executor.yaml" />
    <param name="world_file" value="$(arg world_file)" />
    <param name="problem_file" value="$(arg problem_file)" />
    <param name="report_file" value="$(arg report_file)" />
    <param name="shutdown_on_finish" value="$(arg headless_exit)" />
  </node>

  <node if="$(arg record)" pkg="rosbag" type="record" name="record" output="log"
        args="-O $(arg bag) /tf /tf_static /scan /joint_states /odom /clock /planner/plan
              /world_model/markers /known_objects /executor/progress /executor/status_marker
              /sim/blocks /sim/ground_truth /move_base/current_goal /move_base/NavfnROS/plan
              /move_base/GlobalPlanner/plan /move_base/local_costmap/costmap
              /geometric_check/goal /geometric_check/result /geometric_check/feedback
              /arm_planner/pick_place/goal /arm_planner/pick_place/result
              /move_base/global_costmap/costmap /map" />

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find shoring_bringup)/rviz/sim.rviz" />
</launch>
