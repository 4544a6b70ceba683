# move_base for the Forbot base, in move_base's own layout (load it into the move_base node's
# namespace). Values are the ROS defaults unless a comment says why. Every key is read; the node
# warns, naming the key, about any key it does not support.

base_global_planner: global_planner/GlobalPlanner
base_local_planner: dwa_local_planner/DWAPlannerROS
controller_frequency: 20.0
planner_frequency: 1.0       # move_base's default is 0.0; 1 Hz replans around new obstacles
planner_patience: 5.0
controller_patience: 15.0
oscillation_timeout: 10.0    # default 0.0 (off); 10 s lets the recoveries free a stuck robot
oscillation_distance: 0.5
recovery_behavior_enabled: true
clearing_rotation_allowed: true
conservative_reset_dist: 3.0

# The Forbot base (m, base_link frame), found by both costmaps (costmap_2d searches upwards).
footprint: [[0.35, 0.25], [-0.35, 0.25], [-0.35, -0.25], [0.35, -0.25]]
footprint_padding: 0.0       # default 0.01; the footprint above already has its margin

global_costmap:
  global_frame: map
  robot_base_frame: base_link
  transform_tolerance: 0.3
  publish_frequency: 1.0
  plugins:
    - {name: static_layer, type: "costmap_2d::StaticLayer"}
    - {name: obstacle_layer, type: "costmap_2d::ObstacleLayer"}
    - {name: inflation_layer, type: "costmap_2d::InflationLayer"}
  static_layer:
    track_unknown_space: false   # unknown map cells count as free
    lethal_cost_threshold: 100
  obstacle_layer:
    obstacle_range: 2.5
    raytrace_range: 3.0
    observation_sources: scan
    scan: {data_type: LaserScan, topic: scan, marking: true, clearing: true, inf_is_valid: true}
  inflation_layer:
    inflation_radius: 0.55
    cost_scaling_factor: 10.0

local_costmap:
  global_frame: odom
  robot_base_frame: base_link
  transform_tolerance: 0.3
  publish_frequency: 2.0
  rolling_window: true
  width: 3.0                 # thesis 5.4.2: a 3 m x 3 m local costmap
  height: 3.0
  resolution: 0.05
  plugins:
    - {name: obstacle_layer, type: "costmap_2d::ObstacleLayer"}
    - {name: inflation_layer, type: "costmap_2d::InflationLayer"}
  obstacle_layer:
    obstacle_range: 2.5
    raytrace_range: 3.0
    observation_sources: scan
    scan: {data_type: LaserScan, topic: scan, marking: true, clearing: true, inf_is_valid: true}
  inflation_layer:
    inflation_radius: 0.55
    cost_scaling_factor: 10.0

GlobalPlanner:
  use_dijkstra: false        # global_planner's default is true; A* finds the same cost, faster
  neutral_cost: 50
  cost_factor: 3.0
  lethal_cost: 253
  allow_unknown: true
  default_tolerance: 0.0

DWAPlannerROS:
  max_vel_x: 0.5
  min_vel_x: 0.0
  max_vel_y: 0.0
  min_vel_y: 0.0
  max_vel_theta: 1.0
  min_vel_trans: 0.1
  min_vel_theta: 0.4
  acc_lim_x: 2.5
  acc_lim_theta: 3.2
  sim_time: 1.7
  vx_samples: 6
  vth_samples: 20
  path_distance_bias: 32.0
  goal_distance_bias: 24.0
  occdist_scale: 0.01
  forward_point_distance: 0.325
  xy_goal_tolerance: 0.1
  yaw_goal_tolerance: 0.1
  oscillation_reset_angle: 0.8   # default 0.2; only in-place rotation reversals are suppressed
