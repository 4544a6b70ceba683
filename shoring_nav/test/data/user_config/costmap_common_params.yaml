# A move_base user's configuration in the layout of the ROS navigation tutorial
# (RobotSetup): loaded once into global_costmap and once into local_costmap.
obstacle_range: 2.5
raytrace_range: 3.0
footprint: [[0.35, 0.25], [-0.35, 0.25], [-0.35, -0.25], [0.35, -0.25]]
inflation_radius: 0.55
cost_scaling_factor: 5.0
max_obstacle_height: 2.0
observation_sources: laser_scan_sensor
laser_scan_sensor: {sensor_frame: laser_link, data_type: LaserScan, topic: scan, marking: true, clearing: true, inf_is_valid: true}
