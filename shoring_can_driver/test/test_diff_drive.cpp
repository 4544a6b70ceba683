// Base: cmd_vel to wheel speeds, odometry integration, and the base controller against two
// simulated velocity drives on the virtual bus.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "shoring_can_driver/diff_drive.h"
#include "shoring_can_driver/simulated_chain.h"
#include "shoring_can_driver/virtual_bus.h"

using namespace shoring_can_driver;
using std::chrono::milliseconds;

namespace {
DiffDriveGeometry geometry() { return {0.1, 0.5, 10.0}; }
}  // namespace

TEST(DiffDriveKinematics, StraightTurnAndSaturation) {
  WheelSpeeds s = wheelSpeedsFor(geometry(), 0.5, 0.0);
  EXPECT_DOUBLE_EQ(s.left_rad_s, 5.0);
  EXPECT_DOUBLE_EQ(s.right_rad_s, 5.0);
  s = wheelSpeedsFor(geometry(), 0.0, 1.0);  // turn left in place
  EXPECT_DOUBLE_EQ(s.left_rad_s, -2.5);
  EXPECT_DOUBLE_EQ(s.right_rad_s, 2.5);
  s = wheelSpeedsFor(geometry(), 2.0, 2.0);  // 25 and 15 rad/s asked: scaled to 10 and 6
  EXPECT_DOUBLE_EQ(s.right_rad_s, 10.0);
  EXPECT_DOUBLE_EQ(s.left_rad_s, 6.0);
  EXPECT_DOUBLE_EQ(s.left_rad_s / s.right_rad_s, 15.0 / 25.0) << "curvature kept";
}

TEST(DiffDriveOdometry, StraightLineAndFullCircle) {
  DiffDriveOdometry odom(geometry());
  odom.update(0, 0, 0);
  odom.update(10, 10, 1);  // 1 m straight in 1 s
  EXPECT_NEAR(odom.pose().x_m, 1.0, 1e-12);
  EXPECT_NEAR(odom.pose().y_m, 0.0, 1e-12);
  EXPECT_NEAR(odom.linearVelocity(), 1.0, 1e-12);
  // A full circle of radius 1 m: right wheel on 1.25 m, left on 0.75 m, in 100 steps.
  DiffDriveOdometry circle(geometry());
  const double steps = 100;
  circle.update(0, 0, 0);
  for (int i = 1; i <= steps; ++i) {
    const double f = i / steps;
    circle.update(f * 2 * M_PI * 0.75 / 0.1, f * 2 * M_PI * 1.25 / 0.1, f * 10);
    if (i == 25) {
      EXPECT_NEAR(circle.pose().x_m, 1.0, 1e-9) << "quarter circle";
      EXPECT_NEAR(circle.pose().y_m, 1.0, 1e-9);
      EXPECT_NEAR(circle.pose().yaw_rad, M_PI / 2, 1e-9);
    }
  }
  EXPECT_NEAR(circle.pose().x_m, 0.0, 1e-9);
  EXPECT_NEAR(circle.pose().y_m, 0.0, 1e-9);
  EXPECT_NEAR(circle.pose().yaw_rad, 0.0, 1e-9);
  EXPECT_NEAR(circle.distanceM(), 2 * M_PI, 1e-9);
  EXPECT_NEAR(circle.angularVelocity(), 2 * M_PI / 10, 1e-9);
}

TEST(DiffDriveOdometry, SingleArcIsExactNotSampled) {
  DiffDriveOdometry odom(geometry());
  odom.update(0, 0, 0);
  // Half a turn around the left wheel at once: right wheel travels pi * 0.5 m.
  odom.update(0, M_PI * 0.5 / 0.1, 1);
  EXPECT_NEAR(odom.pose().x_m, 0.0, 1e-9);
  EXPECT_NEAR(odom.pose().y_m, 0.5, 1e-9);
  EXPECT_NEAR(std::fabs(odom.pose().yaw_rad), M_PI, 1e-9);
}

TEST(BaseController, DrivesTheSimulatedBaseAndIntegratesOdometry) {
  BusConfig config = loadBusConfig(std::string(PACKAGE_SOURCE_DIR) + "/config/forbot_bus.yaml");
  config.heartbeat_producer = milliseconds(20);
  config.heartbeat_timeout_factor = 10.0;  // 200 ms: no false heartbeat loss on a loaded machine
  auto bus = std::make_shared<VirtualBus>("base_test");
  SimulatedChain sims(bus, config);
  sims.powerOn();
  VirtualTransport transport(bus);
  CanopenMaster master(transport);
  DriveChain chain(master, config);
  BaseController base(chain, geometry(), "left_wheels", "right_wheels", milliseconds(300));
  master.start();
  chain.init();
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < milliseconds(1000)) {
    base.command(0.3, 0.0);
    std::this_thread::sleep_for(milliseconds(20));
  }
  // Odometry against the simulated wheels' own angles (ground truth of the simulation).
  auto wheel_rad = [&](const char* name) {
    return sims.find(name)->position() / config.drives[0].units.counts_per_unit;
  };
  EXPECT_NEAR(base.linearVelocity(), 0.3, 0.001) << "from the drives' velocity feedback";
  // Commands stop: the base stops after the timeout.
  std::this_thread::sleep_for(milliseconds(500));
  Pose2D p = base.pose();
  const double travelled = 0.1 * (wheel_rad("left_wheels") + wheel_rad("right_wheels")) / 2;
  EXPECT_NEAR(p.x_m, travelled, 0.1 * 2 / 651.9) << "within one encoder count";
  EXPECT_NEAR(p.x_m, 0.3, 0.1) << "about 1 s at 0.3 m/s";
  EXPECT_NEAR(p.y_m, 0.0, 1e-3) << "both sides turn alike";
  std::this_thread::sleep_for(milliseconds(200));
  EXPECT_NEAR(base.pose().x_m, p.x_m, 1e-9);
  EXPECT_EQ(sims.find("left_wheels")->velocity(), 0);
  EXPECT_NEAR(base.linearVelocity(), 0.0, 1e-9);
  // Turn in place, about a quarter turn: 1 rad/s for pi/2 s.
  base.resetOdometry();
  const double left0 = wheel_rad("left_wheels"), right0 = wheel_rad("right_wheels");
  const auto turn = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - turn < milliseconds(1571)) {
    base.command(0.0, 1.0);
    std::this_thread::sleep_for(milliseconds(20));
  }
  EXPECT_NEAR(base.angularVelocity(), 1.0, 0.001);
  base.command(0.0, 0.0);
  std::this_thread::sleep_for(milliseconds(100));
  p = base.pose();
  const double yaw =
      0.1 * ((wheel_rad("right_wheels") - right0) - (wheel_rad("left_wheels") - left0)) / 0.5;
  EXPECT_NEAR(p.yaw_rad, yaw, 1e-3);
  EXPECT_NEAR(p.yaw_rad, M_PI / 2, 0.3);
  EXPECT_NEAR(p.x_m, 0.0, 1e-3);
  master.stop();
}

TEST(BaseController, UnknownDriveNameIsAClearError) {
  BusConfig config = loadBusConfig(std::string(PACKAGE_SOURCE_DIR) + "/config/forbot_bus.yaml");
  auto bus = std::make_shared<VirtualBus>("base_test_2");
  VirtualTransport transport(bus);
  CanopenMaster master(transport);
  DriveChain chain(master, config);
  try {
    BaseController base(chain, geometry(), "left", "right_wheels", milliseconds(300));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no drive 'left'"), std::string::npos);
  }
}
