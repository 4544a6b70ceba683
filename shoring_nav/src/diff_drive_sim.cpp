#include "shoring_nav/diff_drive_sim.h"

#include <algorithm>
#include <cmath>

namespace shoring_nav {

double castRay(const OccupancyMap& map, double x, double y, double angle, double max_range,
               bool unknown_is_wall) {
  const double step = map.resolution_m * 0.5;
  const double c = std::cos(angle), s = std::sin(angle);
  for (double r = 0.0; r <= max_range; r += step) {
    const double px = (x + c * r - map.origin_x_m) / map.resolution_m;
    const double py = (y + s * r - map.origin_y_m) / map.resolution_m;
    if (px < 0 || py < 0 || px >= map.width || py >= map.height) return max_range;
    const int8_t v = map.at(static_cast<unsigned>(px), static_cast<unsigned>(py));
    if (v >= 65 || (unknown_is_wall && v < 0)) return r;
  }
  return max_range;
}

DiffDriveSim::DiffDriveSim(const OccupancyMap& world, const DiffDriveParams& params,
                           const LaserParams& laser)
    : world_(world), params_(params), laser_(laser) {}

void DiffDriveSim::setCommand(const Twist2D& cmd, double now_s) {
  command_ = cmd;
  command_time_s_ = now_s;
}

void DiffDriveSim::step(double now_s, double dt_s) {
  Twist2D target = command_;
  if (now_s - command_time_s_ > params_.command_timeout_s) target = {0.0, 0.0};
  auto approach = [dt_s](double current, double goal, double acc) {
    const double dv = std::clamp(goal - current, -acc * dt_s, acc * dt_s);
    return current + dv;
  };
  velocity_.v = approach(velocity_.v, target.v, params_.acc_lim_x);
  velocity_.w = approach(velocity_.w, target.w, params_.acc_lim_theta);
  // Exact arc integration.
  if (std::abs(velocity_.w) < 1e-9) {
    pose_.x += velocity_.v * std::cos(pose_.yaw) * dt_s;
    pose_.y += velocity_.v * std::sin(pose_.yaw) * dt_s;
  } else {
    const double r = velocity_.v / velocity_.w, yaw1 = pose_.yaw + velocity_.w * dt_s;
    pose_.x += r * (std::sin(yaw1) - std::sin(pose_.yaw));
    pose_.y -= r * (std::cos(yaw1) - std::cos(pose_.yaw));
  }
  pose_.yaw = normalizeAngle(pose_.yaw + velocity_.w * dt_s);
}

bool DiffDriveSim::occupied(double x, double y) const {
  const double px = (x - world_.origin_x_m) / world_.resolution_m;
  const double py = (y - world_.origin_y_m) / world_.resolution_m;
  if (px >= 0 && py >= 0 && px < world_.width && py < world_.height &&
      world_.at(static_cast<unsigned>(px), static_cast<unsigned>(py)) >= 65) {
    return true;
  }
  for (const KnownObject& b : boxes_) {
    const double c = std::cos(-b.pose.yaw), s = std::sin(-b.pose.yaw);
    const double lx = c * (x - b.pose.x) - s * (y - b.pose.y);
    const double ly = s * (x - b.pose.x) + c * (y - b.pose.y);
    if (std::abs(lx) <= b.size_x_m / 2 && std::abs(ly) <= b.size_y_m / 2) return true;
  }
  return false;
}

std::vector<float> DiffDriveSim::scan() const {
  const double c = std::cos(pose_.yaw), s = std::sin(pose_.yaw);
  const double sx = pose_.x + c * laser_.mount.x - s * laser_.mount.y;
  const double sy = pose_.y + s * laser_.mount.x + c * laser_.mount.y;
  const double step = world_.resolution_m * 0.5;
  std::normal_distribution<double> noise(0.0, laser_.noise_stddev_m);
  std::vector<float> ranges(laser_.beams);
  const double increment =
      laser_.beams > 1 ? (laser_.angle_max_rad - laser_.angle_min_rad) / (laser_.beams - 1) : 0.0;
  for (int i = 0; i < laser_.beams; ++i) {
    const double a = pose_.yaw + laser_.mount.yaw + laser_.angle_min_rad + i * increment;
    const double ca = std::cos(a), sa = std::sin(a);
    double hit = laser_.range_max_m + 1.0;
    for (double r = laser_.range_min_m; r <= laser_.range_max_m; r += step) {
      if (occupied(sx + ca * r, sy + sa * r)) {
        hit = r;
        break;
      }
    }
    if (hit <= laser_.range_max_m && laser_.noise_stddev_m > 0.0) {
      hit = std::clamp(hit + noise(rng_), laser_.range_min_m, laser_.range_max_m);
    }
    ranges[i] = static_cast<float>(hit);
  }
  return ranges;
}

bool DiffDriveSim::inCollision() const {
  const Polygon p = transformFootprint(params_.footprint, pose_);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Point2& a = p[k];
    const Point2& b = p[(k + 1) % p.size()];
    const int steps = std::max(1, int(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / 0.01)));
    for (int sidx = 0; sidx <= steps; ++sidx) {
      const double t = double(sidx) / steps;
      if (occupied(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y))) return true;
    }
  }
  return occupied(pose_.x, pose_.y);
}

}  // namespace shoring_nav
