// A kinematic differential-drive robot in an occupancy map with boxes, and a planar laser
// scanner ray-cast in that world: the stand-in for the robot base in node tests until the
// Bullet world exists. Velocities follow the command under acceleration limits; a command older
// than command_timeout_s brings the robot to a stop.
#pragma once

#include <random>
#include <vector>

#include "shoring_nav/costmap.h"
#include "shoring_nav/geometry.h"
#include "shoring_nav/map.h"

namespace shoring_nav {

struct LaserParams {
  Pose2D mount;  // sensor pose in the robot frame
  double angle_min_rad = -3 * M_PI / 4;
  double angle_max_rad = 3 * M_PI / 4;
  int beams = 541;  // SICK LMS100: 270 degrees at 0.5 degrees
  double range_min_m = 0.05;
  double range_max_m = 20.0;
  double noise_stddev_m = 0.0;
};

struct DiffDriveParams {
  double acc_lim_x = 2.5;
  double acc_lim_theta = 3.2;
  double command_timeout_s = 0.5;
  Polygon footprint = circleFootprint(0.3);
};

class DiffDriveSim {
 public:
  DiffDriveSim(const OccupancyMap& world, const DiffDriveParams& params = {},
               const LaserParams& laser = {});

  void setPose(const Pose2D& pose) { pose_ = pose; }
  const Pose2D& pose() const { return pose_; }
  const Twist2D& velocity() const { return velocity_; }
  void addBox(const KnownObject& box) { boxes_.push_back(box); }
  const std::vector<KnownObject>& boxes() const { return boxes_; }

  void setCommand(const Twist2D& cmd, double now_s);
  void step(double now_s, double dt_s);
  // Ranges of one scan from the current pose (range_max + 1 where nothing is hit, which
  // readers treat as a max-range reading).
  std::vector<float> scan() const;
  const LaserParams& laser() const { return laser_; }
  // True when the footprint overlaps an occupied map cell or a box.
  bool inCollision() const;
  bool occupied(double x, double y) const;

 private:
  OccupancyMap world_;
  DiffDriveParams params_;
  LaserParams laser_;
  std::vector<KnownObject> boxes_;
  Pose2D pose_;
  Twist2D velocity_;
  Twist2D command_;
  double command_time_s_ = -1e9;
  mutable std::mt19937 rng_{42};
};

// Ray cast in an occupancy map (cells >= 65 or unknown count as hits for unknown_is_wall):
// distance to the first occupied cell along the ray, or max_range if none.
double castRay(const OccupancyMap& map, double x, double y, double angle, double max_range,
               bool unknown_is_wall = false);

}  // namespace shoring_nav
