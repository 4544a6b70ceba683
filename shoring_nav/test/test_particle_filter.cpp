#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "shoring_nav/diff_drive_sim.h"
#include "shoring_nav/particle_filter.h"
#include "test_util.h"

using namespace shoring_nav;
using shoring_nav_test::fillRect;
using shoring_nav_test::makeMap;

namespace {
// A 10 m x 8 m room with an asymmetric set of furniture, so that one pose explains the scans.
OccupancyMap furnishedRoom() {
  OccupancyMap map = makeMap(200, 160, 0.05);
  fillRect(map, 0, 0, 200, 2);
  fillRect(map, 0, 158, 200, 160);
  fillRect(map, 0, 0, 2, 160);
  fillRect(map, 198, 0, 200, 160);
  fillRect(map, 40, 100, 70, 106);    // shelf
  fillRect(map, 130, 30, 136, 80);    // partition
  fillRect(map, 150, 110, 160, 120);  // pillar
  fillRect(map, 60, 20, 64, 50);      // cabinet
  return map;
}

LaserScan scanOf(const DiffDriveSim& sim) {
  LaserScan scan;
  scan.angle_min_rad = sim.laser().angle_min_rad;
  scan.angle_increment_rad =
      (sim.laser().angle_max_rad - sim.laser().angle_min_rad) / (sim.laser().beams - 1);
  scan.range_min_m = sim.laser().range_min_m;
  scan.range_max_m = sim.laser().range_max_m;
  scan.ranges_m = sim.scan();
  return scan;
}
}  // namespace

TEST(ParticleFilter, LikelihoodFieldDistances) {
  const OccupancyMap map = furnishedRoom();
  ParticleFilter pf(map);
  EXPECT_NEAR(pf.likelihoodDistance(0.02, 4.0), 0.0, 1e-6);
  EXPECT_NEAR(pf.likelihoodDistance(0.575, 4.025), 0.5, 1e-6);  // 10 cells from the wall's x = 1
  EXPECT_NEAR(pf.likelihoodDistance(5.0, 6.5), 1.4, 1e-6);      // 28 cells below the top wall
  OccupancyMap sparse = makeMap(100, 100, 0.05);
  fillRect(sparse, 0, 0, 1, 1);
  ParticleFilter far(sparse);
  EXPECT_NEAR(far.likelihoodDistance(3.0, 3.0), 2.0, 1e-6);  // capped at max_dist
}

TEST(ParticleFilter, ConvergesFromAWrongInitialGuess) {
  const OccupancyMap map = furnishedRoom();
  LaserParams laser;
  laser.noise_stddev_m = 0.02;
  DiffDriveSim sim(map, {}, laser);
  const Pose2D start{3.0, 3.0, 0.3};
  sim.setPose(start);
  ParticleFilterParams params;
  params.max_particles = 3000;
  ParticleFilter pf(map, params, 11);
  // The guess is 0.8 m and 0.4 rad off; its spread covers the truth.
  pf.initialize({3.6, 2.5, 0.7}, 0.6, 0.6, 0.4);
  const std::size_t initial = pf.particles().size();
  // Odometry drifts: it sees 3 % more translation and a yaw bias than the robot really does.
  Pose2D odom{0.0, 0.0, 0.0};
  const Twist2D cmds[] = {{0.4, 0.0}, {0.3, 0.3}, {0.4, 0.0}, {0.2, -0.4}, {0.4, 0.0}};
  double t = 0.0;
  int updates = 0;
  for (const Twist2D& cmd : cmds) {
    for (int k = 0; k < 60; ++k, t += 0.05) {
      const Pose2D before = sim.pose();
      sim.setCommand(cmd, t);
      sim.step(t, 0.05);
      const Pose2D after = sim.pose();
      // Robot-frame increment, scaled, re-applied in the odom frame.
      const double c = std::cos(before.yaw), s = std::sin(before.yaw);
      const double fx = c * (after.x - before.x) + s * (after.y - before.y);
      const double fy = -s * (after.x - before.x) + c * (after.y - before.y);
      const double dyaw = normalizeAngle(after.yaw - before.yaw) * 1.02;
      odom.x += 1.03 * (std::cos(odom.yaw) * fx - std::sin(odom.yaw) * fy);
      odom.y += 1.03 * (std::sin(odom.yaw) * fx + std::cos(odom.yaw) * fy);
      odom.yaw = normalizeAngle(odom.yaw + dyaw);
      if (pf.update(odom, scanOf(sim))) ++updates;
    }
  }
  const Pose2D est = pf.estimate();
  EXPECT_GT(updates, 10);
  EXPECT_LT(distance(est, sim.pose()), 0.15)
      << est.x << " " << est.y << " vs " << sim.pose().x << " " << sim.pose().y;
  EXPECT_LT(std::abs(normalizeAngle(est.yaw - sim.pose().yaw)), 0.1);
  EXPECT_LT(pf.particles().size(), std::size_t(params.max_particles));
  (void)initial;
  const std::vector<double> cov = pf.covariance();
  EXPECT_LT(cov[0], 0.05);
  EXPECT_LT(cov[4], 0.05);
}

TEST(ParticleFilter, StaysLostWithoutTheLaser) {
  // The same motion without scan information cannot fix the initial error: the test above
  // converges because of the sensor model, not by construction.
  const OccupancyMap map = furnishedRoom();
  DiffDriveSim sim(map);
  sim.setPose({3.0, 3.0, 0.3});
  ParticleFilter pf(map, {}, 11);
  pf.initialize({3.6, 2.5, 0.7}, 0.6, 0.6, 0.4);
  Pose2D odom = sim.pose();
  LaserScan empty;
  empty.range_max_m = 20.0;
  double t = 0.0;
  for (int k = 0; k < 200; ++k, t += 0.05) {
    sim.setCommand({0.4, 0.0}, t);
    sim.step(t, 0.05);
    odom = sim.pose();
    pf.update(odom, empty);
  }
  EXPECT_GT(distance(pf.estimate(), sim.pose()), 0.3);
}

TEST(ParticleFilter, KldSamplingAdaptsTheParticleCount) {
  const OccupancyMap map = furnishedRoom();
  DiffDriveSim sim(map);
  sim.setPose({3.0, 3.0, 0.0});
  ParticleFilterParams params;
  params.resample_interval = 1;
  params.max_particles = 4000;
  ParticleFilter wide(map, params, 5), tight(map, params, 5);
  wide.initialize({5.0, 4.0, 0.0}, 2.0, 2.0, 3.0);
  tight.initialize({3.0, 3.0, 0.0}, 0.05, 0.05, 0.03);
  ASSERT_TRUE(wide.update({0, 0, 0}, scanOf(sim)));
  ASSERT_TRUE(tight.update({0, 0, 0}, scanOf(sim)));
  EXPECT_LT(tight.particles().size(), 1000u);
  EXPECT_GT(wide.particles().size(), 3 * tight.particles().size());
  EXPECT_GE(tight.particles().size(), std::size_t(params.min_particles));
}

TEST(ParticleFilter, FixedSizeResamplingKeepsTheCount) {
  const OccupancyMap map = furnishedRoom();
  ParticleFilterParams params;
  params.adaptive = false;
  params.max_particles = 800;
  params.resample_interval = 1;
  ParticleFilter pf(map, params, 5);
  DiffDriveSim sim(map);
  sim.setPose({3.0, 3.0, 0.0});
  pf.initialize({3.0, 3.0, 0.0}, 0.2, 0.2, 0.1);
  pf.forceUpdate();
  ASSERT_TRUE(pf.update({0, 0, 0}, scanOf(sim)));
  EXPECT_EQ(pf.particles().size(), 800u);
}

TEST(ParticleFilter, BadParametersAndInitialPosesAreNamed) {
  const OccupancyMap map = makeMap(40, 40, 0.05);
  auto message = [&](const ParticleFilterParams& params) -> std::string {
    try {
      ParticleFilter filter(map, params);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "accepted";
  };
  ParticleFilterParams p;
  EXPECT_EQ(message(p), "accepted");
  p.odom_alpha1 = std::nan("");
  EXPECT_NE(message(p).find("odom_alpha1 is nan"), std::string::npos) << message(p);
  p = {};
  p.min_particles = 0;
  EXPECT_NE(message(p).find("min_particles"), std::string::npos) << message(p);
  p = {};
  p.max_particles = kMaxParticles + 1;
  EXPECT_NE(message(p).find("max_particles"), std::string::npos) << message(p);
  p = {};
  p.laser_sigma_hit = 0.0;  // the open end of (0, 10]
  EXPECT_NE(message(p).find("laser_sigma_hit"), std::string::npos) << message(p);
  p = {};
  p.laser_z_hit = p.laser_z_rand = 0.0;
  EXPECT_NE(message(p).find("laser_z_hit + laser_z_rand"), std::string::npos) << message(p);
  // initialize() refuses what would make NaN particles, and keeps the ones it had
  ParticleFilter filter(map, ParticleFilterParams{});
  filter.initialize({1.0, 1.0, 0.0}, 0.1, 0.1, 0.1);
  const std::size_t count = filter.particles().size();
  EXPECT_THROW(filter.initialize({std::nan(""), 1.0, 0.0}, 0.1, 0.1, 0.1), std::invalid_argument);
  EXPECT_THROW(filter.initialize({1.0, 1.0, 0.0}, -0.1, 0.1, 0.1), std::invalid_argument);
  ASSERT_EQ(filter.particles().size(), count);
  for (const Particle& particle : filter.particles()) {
    EXPECT_TRUE(std::isfinite(particle.pose.x) && std::isfinite(particle.pose.yaw));
  }
}
