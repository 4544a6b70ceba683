<launch>
  <!-- The arm planner with the robot description of shoring_description. -->
  <arg name="load_description" default="true"/>
  <arg name="publish_robot_tf" default="false"/>
  <include if="$(arg load_description)" file="$(find shoring_description)/launch/description.launch">
    <arg name="publish_tf" value="$(arg publish_robot_tf)"/>
  </include>
  <node pkg="shoring_arm" type="arm_planner" name="arm_planner" output="screen">
    <rosparam command="load" file="$(find shoring_arm)/config/arm_planner.yaml"/>
  </node>
</launch>
