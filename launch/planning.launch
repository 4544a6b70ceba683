<!-- Abstract planning with grounding: the world model publishes the world's frames and
     markers; the planner plans the tower offline (the rule of thesis 6.1) until the
     geometric dispatcher exists. View in rviz with the fixed frame "world", a TF display and
     a MarkerArray display on /world_model/markers.

     roslaunch shoring_bringup planning.launch [world_file:=...] [problem_file:=...] [rviz:=true]  -->
<launch>
  <arg name="world_file" default="$(find shoring_grounding)/config/thesis_example.yaml" />
  <arg name="problem_file" default="$(find shoring_task_planner)/problems/shoring_table6_1_variant4.yaml" />
  <arg name="geometric_check_action" default="" doc="a GeometricCheck server; empty: plan offline" />

  <node pkg="shoring_grounding" type="world_model" name="world_model" output="screen" required="true">
    <param name="world_file" value="$(arg world_file)" />
  </node>

  <node pkg="shoring_task_planner" type="planner_node" name="planner" output="screen">
    <param name="problem_file" value="$(arg problem_file)" />
    <param name="geometric_check_action" value="$(arg geometric_check_action)" />
    <param name="offline_verifier" value="thesis" />
  </node>

  <arg name="rviz" default="false" doc="start rviz with rviz/planning.rviz" />
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find shoring_bringup)/rviz/planning.rviz" />
</launch>
