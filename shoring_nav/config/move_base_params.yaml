# move_base parameters (move_base's names; values are its defaults unless a comment says why).
global_frame: map
robot_base_frame: base_link
controller_frequency: 20.0
planner_frequency: 1.0       # move_base's default is 0.0; 1 Hz replans around new obstacles
planner_patience: 5.0
controller_patience: 15.0
oscillation_timeout: 10.0    # default 0.0 (off); 10 s lets the recoveries free a stuck robot
oscillation_distance: 0.5
recovery_behavior_enabled: true
clearing_rotation_allowed: true
conservative_reset_dist: 3.0
publish_frequency: 2.0
transform_tolerance: 0.3

# The Forbot base (m, base_link frame).
footprint: [[0.35, 0.25], [-0.35, 0.25], [-0.35, -0.25], [0.35, -0.25]]

global_costmap:
  rolling_window: false
  track_unknown_space: false
  obstacle_layer: {obstacle_range: 2.5, raytrace_range: 3.0}
  inflation_layer: {inflation_radius: 0.55, cost_scaling_factor: 10.0}

local_costmap:
  rolling_window: true
  width: 3.0                 # thesis 5.4.2: a 3 m x 3 m local costmap
  height: 3.0
  resolution: 0.05
  obstacle_layer: {obstacle_range: 2.5, raytrace_range: 3.0}
  inflation_layer: {inflation_radius: 0.55, cost_scaling_factor: 10.0}

GlobalPlanner:
  use_dijkstra: true
  neutral_cost: 50
  cost_factor: 3.0
  lethal_cost: 253
  allow_unknown: true
  default_tolerance: 0.0

DWAPlannerROS:
  max_vel_x: 0.5
  min_vel_x: 0.0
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
