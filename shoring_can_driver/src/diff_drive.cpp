#include "shoring_can_driver/diff_drive.h"

#include <cmath>
#include <stdexcept>

namespace shoring_can_driver {

WheelSpeeds wheelSpeedsFor(const DiffDriveGeometry& g, double v, double w) {
  WheelSpeeds s;
  s.left_rad_s = (v - w * g.track_width_m / 2) / g.wheel_radius_m;
  s.right_rad_s = (v + w * g.track_width_m / 2) / g.wheel_radius_m;
  const double peak = std::max(std::fabs(s.left_rad_s), std::fabs(s.right_rad_s));
  if (peak > g.max_wheel_speed_rad_s) {
    const double scale = g.max_wheel_speed_rad_s / peak;
    s.left_rad_s *= scale;
    s.right_rad_s *= scale;
  }
  return s;
}

void DiffDriveOdometry::reset(const Pose2D& pose) {
  pose_ = pose;
  linear_m_s_ = angular_rad_s_ = distance_m_ = 0.0;
}

void DiffDriveOdometry::update(double left_rad, double right_rad, double t_s,
                               std::optional<WheelSpeeds> measured) {
  if (!last_left_) {
    last_left_ = left_rad;
    last_right_ = right_rad;
    last_t_ = t_s;
    return;
  }
  const double dl = (left_rad - *last_left_) * geometry_.wheel_radius_m;
  const double dr = (right_rad - *last_right_) * geometry_.wheel_radius_m;
  const double dt = t_s - *last_t_;
  last_left_ = left_rad;
  last_right_ = right_rad;
  last_t_ = t_s;
  const double ds = (dl + dr) / 2;
  const double dyaw = (dr - dl) / geometry_.track_width_m;
  if (std::fabs(dyaw) < 1e-9) {
    pose_.x_m += ds * std::cos(pose_.yaw_rad);
    pose_.y_m += ds * std::sin(pose_.yaw_rad);
  } else {
    // Exact arc of radius ds / dyaw.
    const double radius = ds / dyaw;
    pose_.x_m += radius * (std::sin(pose_.yaw_rad + dyaw) - std::sin(pose_.yaw_rad));
    pose_.y_m -= radius * (std::cos(pose_.yaw_rad + dyaw) - std::cos(pose_.yaw_rad));
  }
  pose_.yaw_rad = std::remainder(pose_.yaw_rad + dyaw, 2 * M_PI);
  distance_m_ += std::fabs(ds);
  if (measured) {
    const double vl = measured->left_rad_s * geometry_.wheel_radius_m;
    const double vr = measured->right_rad_s * geometry_.wheel_radius_m;
    linear_m_s_ = (vl + vr) / 2;
    angular_rad_s_ = (vr - vl) / geometry_.track_width_m;
  } else if (dt > 0) {
    linear_m_s_ = ds / dt;
    angular_rad_s_ = dyaw / dt;
  }
}

BaseController::BaseController(DriveChain& chain, DiffDriveGeometry geometry,
                               std::string left_drive, std::string right_drive,
                               std::chrono::milliseconds command_timeout)
    : chain_(chain),
      geometry_(geometry),
      left_(chain.indexOf(left_drive)),
      right_(chain.indexOf(right_drive)),
      timeout_(command_timeout),
      odometry_(geometry) {
  if (left_ < 0 || right_ < 0) {
    throw std::invalid_argument("base: the bus configuration has no drive '" +
                                (left_ < 0 ? left_drive : right_drive) + "'");
  }
  chain_.setSetpointSource([this](std::chrono::steady_clock::time_point now,
                                  std::vector<double>& t) { return onSync(now, t); });
}

void BaseController::command(double v, double w) {
  std::lock_guard<std::mutex> lock(mutex_);
  wheels_ = wheelSpeedsFor(geometry_, std::isfinite(v) ? v : 0.0, std::isfinite(w) ? w : 0.0);
  last_command_ = std::chrono::steady_clock::now();
}

void BaseController::integrate(std::chrono::steady_clock::time_point now) {
  const Cia402Drive& l = chain_.drive(size_t(left_));
  const Cia402Drive& r = chain_.drive(size_t(right_));
  if (!l.hasFeedback() || !r.hasFeedback()) return;
  std::optional<WheelSpeeds> measured;
  if (l.hasVelocityFeedback() && r.hasVelocityFeedback()) {
    measured = WheelSpeeds{l.velocityRadS(), r.velocityRadS()};
  }
  odometry_.update(l.positionRad(), r.positionRad(),
                   std::chrono::duration<double>(now - epoch_).count(), measured);
}

void BaseController::updateOdometry() {
  std::lock_guard<std::mutex> lock(mutex_);
  integrate(std::chrono::steady_clock::now());
}

bool BaseController::onSync(std::chrono::steady_clock::time_point now,
                            std::vector<double>& targets) {
  std::lock_guard<std::mutex> lock(mutex_);
  integrate(now);
  if (now - last_command_ > timeout_) wheels_ = WheelSpeeds{};  // no commands: stand still
  targets[size_t(left_)] = wheels_.left_rad_s;
  targets[size_t(right_)] = wheels_.right_rad_s;
  return true;
}

Pose2D BaseController::pose() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return odometry_.pose();
}
double BaseController::linearVelocity() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return odometry_.linearVelocity();
}
double BaseController::angularVelocity() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return odometry_.angularVelocity();
}
WheelSpeeds BaseController::lastWheelSpeeds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return wheels_;
}
void BaseController::resetOdometry(const Pose2D& pose) {
  std::lock_guard<std::mutex> lock(mutex_);
  odometry_.reset(pose);
}

}  // namespace shoring_can_driver
