<launch>
  <!-- Loads the robot description and publishes the fixed and joint frames of the robot. -->
  <arg name="publish_tf" default="true"/>
  <param name="robot_description" textfile="$(find shoring_description)/urdf/shoring_robot.urdf"/>
  <node if="$(arg publish_tf)" pkg="robot_state_publisher" type="robot_state_publisher"
        name="robot_state_publisher"/>
</launch>
