<!-- A rosbag of a mission: tf, scan, joint_states, odometry, the plan, the executor's progress
     and the GeometricCheck and pick_place traffic, split into files of split_size_mb (kept:
     rosbag closes every finished split file, and a file cut short by a crash is reindexed with
     `rosbag reindex`). robot.launch includes it with record:=true; it also runs beside
     sim.launch or on its own:

         roslaunch shoring_bringup record.launch [bag_prefix:=PATH] [split_size_mb:=1024] -->
<launch>
  <arg name="bag_prefix" default="$(optenv ROS_HOME /tmp)/mission" doc="files PATH_DATE-TIME_N.bag" />
  <arg name="split_size_mb" default="1024" />
  <arg name="max_splits" default="0" doc="0: keep every split file" />
  <arg name="machine" default="" doc="the machine tag to record on (robot.launch: planning_machine)" />
  <node machine="$(arg machine)" pkg="rosbag" type="record" name="record" output="log"
        args="-o $(arg bag_prefix) --split --size=$(arg split_size_mb) --max-splits=$(arg max_splits)
              /tf /tf_static /scan /joint_states /odom /planner/plan /executor/progress
              /geometric_check/goal /geometric_check/result /geometric_check/feedback
              /geometric_check/status /geometric_check/cancel
              /arm_planner/pick_place/goal /arm_planner/pick_place/result
              /arm_driver/follow_joint_trajectory/goal /arm_driver/follow_joint_trajectory/result
              /move_base/goal /move_base/result /move_base/current_goal /cmd_vel
              /diagnostics /rosout_agg /map" />
</launch>
