// One planar laser scan, as the library's consumers take it (the costmap's obstacle layer and
// the particle filter): sensor_LaserScan's fields without ROS, and the sensor's pose in the
// frame the consumer asks for.
#pragma once

#include <vector>

#include "shoring_nav/geometry.h"

namespace shoring_nav {

struct LaserScan {
  // LayeredCostmap::addScan: in the costmap's frame; ParticleFilter::update: in the robot's
  // base frame (the mount).
  Pose2D sensor_pose;
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 0.0;
  std::vector<float> ranges_m;  // NaN: invalid; +inf or >= range_max_m: no return (REP 117)
};

}  // namespace shoring_nav
