<!-- Task planning with geometric checks (thesis 5.1, 5.3): the planner sends every candidate
     action to the dispatcher, which asks move_base (moveTo) or the arm planner (grab, put) in a
     world whose tower and heap stand in the given map.

     Frames: the world file's fixed frame is `map`, move_base's global frame (the dispatcher
     refuses a world whose frame differs from its ~global_frame), so the world_model publishes
     its frames under `map` and no extra transform is needed. In rviz: fixed frame `map`, a Map
     display on /map, a TF display, MarkerArrays on /world_model/markers and /known_objects.

     roslaunch shoring_bringup geometric_planning.launch [map_file:=...] [world_file:=...]
         [problem_file:=...] [rviz:=true]

     The arm planner draws its tool path and collision boxes in base_link. No robot stands
     anywhere here (every check assumes the robot at the state's position), so for rviz a
     static transform puts base_link at tower position 1 (`arm_markers_at`), where the plan's
     first put is checked.  -->
<launch>
  <arg name="map_file" default="$(find shoring_grounding)/config/dispatch_room.yaml" />
  <arg name="world_file" default="$(find shoring_grounding)/config/dispatch_room_world.yaml" />
  <arg name="problem_file" default="$(find shoring_task_planner)/problems/shoring_table6_1_variant4.yaml" />
  <arg name="global_frame" default="map" doc="move_base's global frame = the world's frame" />

  <node pkg="shoring_nav" type="map_server" name="map_server" args="$(arg map_file)">
    <param name="frame_id" value="$(arg global_frame)" />
  </node>
  <node pkg="shoring_nav" type="move_base" name="move_base" output="screen">
    <rosparam file="$(find shoring_nav)/config/move_base_params.yaml" command="load" />
    <param name="global_frame" value="$(arg global_frame)" />
  </node>

  <param name="robot_description" textfile="$(find shoring_description)/urdf/shoring_robot.urdf" />
  <node pkg="shoring_arm" type="arm_planner" name="arm_planner" output="screen">
    <rosparam command="load" file="$(find shoring_arm)/config/arm_planner.yaml" />
  </node>

  <node pkg="shoring_grounding" type="world_model" name="world_model" output="screen">
    <param name="world_file" value="$(arg world_file)" />
  </node>
  <node pkg="shoring_grounding" type="dispatcher" name="dispatcher" output="screen" required="true">
    <param name="world_file" value="$(arg world_file)" />
    <param name="global_frame" value="$(arg global_frame)" />
  </node>

  <node pkg="shoring_task_planner" type="planner_node" name="planner" output="screen">
    <param name="problem_file" value="$(arg problem_file)" />
    <param name="geometric_check_action" value="/geometric_check" />
    <param name="server_wait_s" value="30.0" />
  </node>

  <arg name="rviz" default="false" doc="start rviz with rviz/geometric_planning.rviz" />
  <arg name="arm_markers_at" default="mpos_t1_1" doc="frame at which base_link is drawn" />
  <node pkg="tf2_ros" type="static_transform_publisher" name="arm_markers_frame"
        args="0 0 0 0 0 0 $(arg arm_markers_at) base_link" />
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find shoring_bringup)/rviz/geometric_planning.rviz" />
</launch>
