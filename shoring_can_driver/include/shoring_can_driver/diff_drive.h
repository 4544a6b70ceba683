// Six-wheeled differential (skid-steer) drive of the Forbot base: the three wheels of a side
// are driven together, so the base is a differential drive with an effective track width
// (wider than the geometric one, to account for the wheels' lateral slip when turning).
#pragma once

#include <chrono>
#include <mutex>
#include <optional>

#include "shoring_can_driver/drive_chain.h"

namespace shoring_can_driver {

struct DiffDriveGeometry {
  double wheel_radius_m = 0.1;
  double track_width_m = 0.5;  // effective, between the left and right wheel contact lines
  double max_wheel_speed_rad_s = 10.0;
};

struct WheelSpeeds {
  double left_rad_s = 0.0;
  double right_rad_s = 0.0;
};

// cmd_vel (m/s, rad/s) to wheel speeds; scaled down together when one exceeds the maximum,
// so the path's curvature is kept.
WheelSpeeds wheelSpeedsFor(const DiffDriveGeometry& geometry, double linear_m_s,
                           double angular_rad_s);

struct Pose2D {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

// Dead reckoning from the wheels' angles (exact arcs between samples).
class DiffDriveOdometry {
 public:
  explicit DiffDriveOdometry(DiffDriveGeometry geometry) : geometry_(geometry) {}

  // Wheel angles (rad, cumulative) at time t; the first call only sets the reference. The
  // velocities come from the wheel speeds when given (drives report them), otherwise from the
  // angle differences.
  void update(double left_rad, double right_rad, double t_s,
              std::optional<WheelSpeeds> measured = std::nullopt);
  void reset(const Pose2D& pose = {});

  Pose2D pose() const { return pose_; }
  double linearVelocity() const { return linear_m_s_; }
  double angularVelocity() const { return angular_rad_s_; }
  double distanceM() const { return distance_m_; }

 private:
  DiffDriveGeometry geometry_;
  Pose2D pose_;
  std::optional<double> last_left_, last_right_, last_t_;
  double linear_m_s_ = 0.0;
  double angular_rad_s_ = 0.0;
  double distance_m_ = 0.0;
};

// The base on a DriveChain of two profile-velocity drives (left, right): cmd_vel in, wheel
// speeds on each SYNC, odometry from the position feedback. Stops when commands stop coming.
class BaseController {
 public:
  BaseController(DriveChain& chain, DiffDriveGeometry geometry, std::string left_drive,
                 std::string right_drive, std::chrono::milliseconds command_timeout);

  void command(double linear_m_s, double angular_rad_s);
  // Integrates the latest wheel feedback (also done on every SYNC); call it to keep the
  // odometry current while the chain is halted, in fault or replaying a log.
  void updateOdometry();
  Pose2D pose() const;
  double linearVelocity() const;
  double angularVelocity() const;
  WheelSpeeds lastWheelSpeeds() const;
  void resetOdometry(const Pose2D& pose = {});

 private:
  bool onSync(std::chrono::steady_clock::time_point now, std::vector<double>& targets);
  void integrate(std::chrono::steady_clock::time_point now);  // with mutex_ held

  DriveChain& chain_;
  const DiffDriveGeometry geometry_;
  const int left_, right_;
  const std::chrono::milliseconds timeout_;
  mutable std::mutex mutex_;
  DiffDriveOdometry odometry_;
  WheelSpeeds wheels_;
  std::chrono::steady_clock::time_point last_command_{};
  std::chrono::steady_clock::time_point epoch_ = std::chrono::steady_clock::now();
};

}  // namespace shoring_can_driver
