// Monte Carlo localization as AMCL does it: a differential-drive odometry motion model
// (alpha1..alpha4), a likelihood-field laser model (z_hit, z_rand, sigma_hit, on a distance
// field of the map's occupied cells) and KLD-adaptive (or fixed-size) resampling.
// Not thread-safe; the node serialises calls.
#pragma once

#include <random>
#include <vector>

#include "shoring_nav/costmap.h"
#include "shoring_nav/geometry.h"
#include "shoring_nav/laser_scan.h"
#include "shoring_nav/map.h"

namespace shoring_nav {

struct ParticleFilterParams {
  int min_particles = 100;
  int max_particles = 5000;
  bool adaptive = true;  // false: always max_particles
  double kld_err = 0.01;
  double kld_z = 0.99;
  double update_min_d = 0.2;       // m of travel between filter updates
  double update_min_a = M_PI / 6;  // rad of rotation between filter updates
  int resample_interval = 2;       // filter updates between resamplings
  double odom_alpha1 = 0.2;        // rotation noise from rotation
  double odom_alpha2 = 0.2;        // rotation noise from translation
  double odom_alpha3 = 0.2;        // translation noise from translation
  double odom_alpha4 = 0.2;        // translation noise from rotation
  double laser_z_hit = 0.95;
  double laser_z_rand = 0.05;
  double laser_sigma_hit = 0.2;            // m
  double laser_likelihood_max_dist = 2.0;  // m
  int laser_max_beams = 30;
  double bin_size_xy_m = 0.5;  // KLD histogram
  double bin_size_yaw_rad = 10.0 * M_PI / 180.0;
};

struct Particle {
  Pose2D pose;
  double weight = 0.0;
};

// Throws std::invalid_argument naming the first parameter (by AMCL's name) that is not finite
// or outside its range: counts 1..kMaxParticles, probabilities in (0, 1), noise factors 0..10,
// distances 0..100 m, ...
constexpr int kMaxParticles = 1000000;
void checkParticleFilterParams(const ParticleFilterParams& params);

class ParticleFilter {
 public:
  ParticleFilter(const OccupancyMap& map, const ParticleFilterParams& params = {},
                 unsigned seed = 1);

  // Spreads max(min_particles, ...) particles around a pose (initialpose). A mean that is not
  // finite or a standard deviation that is negative or not finite is std::invalid_argument.
  void initialize(const Pose2D& mean, double std_x_m, double std_y_m, double std_yaw_rad);
  // Odometry pose (odom frame) and a scan at the same time, its sensor_pose the laser's mount
  // in the base frame. Returns true when the filter
  // moved, weighted (and maybe resampled) the particles; false while the robot has moved less
  // than update_min_d / update_min_a since the last update (the first call only anchors).
  bool update(const Pose2D& odom_pose, const LaserScan& scan);
  void forceUpdate() { force_update_ = true; }

  Pose2D estimate() const;
  // Covariance of x, y and yaw (row-major 3x3) around the estimate.
  std::vector<double> covariance() const;
  const std::vector<Particle>& particles() const { return particles_; }
  double likelihoodDistance(double x, double y) const;

 private:
  void buildLikelihoodField();
  void motionUpdate(const Pose2D& from, const Pose2D& to);
  void sensorUpdate(const LaserScan& scan);
  void resample();
  int kldLimit(int bins) const;

  OccupancyMap map_;
  ParticleFilterParams params_;
  std::mt19937 rng_;
  std::vector<float> distance_m_;  // per map cell: distance to the nearest occupied cell
  std::vector<Particle> particles_;
  Pose2D last_odom_;
  bool have_odom_ = false;
  bool force_update_ = false;
  int updates_since_resample_ = 0;
};

}  // namespace shoring_nav
