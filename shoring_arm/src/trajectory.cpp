#include "shoring_arm/trajectory.h"

#include <algorithm>
#include <cmath>

namespace shoring_arm {
namespace {

// Straight-line directions closer than this (cosine) form one run without a stop: the
// small corners of a Cartesian line's IK steps; sharper corners stop the arm.
constexpr double kSmoothCornerCosine = 0.995;

// A run of waypoints followed at one trapezoidal profile of the path length s (joint-space
// Euclidean arc length), limited so that every joint stays within its velocity and
// acceleration limit on every segment of the run.
struct Run {
  std::vector<JointValues> waypoints;
  std::vector<double> arc_m;  // cumulative arc length at each waypoint
  double rate_limit = 0.0, accel_limit = 0.0, accel_time_s = 0.0, peak_rate = 0.0;
  double duration_s = 0.0;

  void plan(const std::array<JointLimit, kArmDof>& limits) {
    rate_limit = accel_limit = 1e300;
    arc_m.assign(1, 0.0);
    for (size_t k = 1; k < waypoints.size(); ++k) {
      const double length = jointDistance(waypoints[k - 1], waypoints[k]);
      arc_m.push_back(arc_m.back() + length);
      if (length <= 0.0) continue;
      for (int j = 0; j < kArmDof; ++j) {
        const double share = std::abs(waypoints[k][j] - waypoints[k - 1][j]) / length;
        if (share <= 0.0) continue;
        rate_limit = std::min(rate_limit, limits[j].velocity_rad_s / share);
        accel_limit = std::min(accel_limit, limits[j].acceleration_rad_s2 / share);
      }
    }
    const double total = arc_m.back();
    if (total <= 0.0) return;
    if (total >= rate_limit * rate_limit / accel_limit) {
      accel_time_s = rate_limit / accel_limit;
      peak_rate = rate_limit;
      duration_s = total / rate_limit + accel_time_s;
    } else {
      accel_time_s = std::sqrt(total / accel_limit);
      peak_rate = accel_limit * accel_time_s;
      duration_s = 2.0 * accel_time_s;
    }
  }

  // Arc length, its rate and acceleration at time t.
  void profile(double t, double& s, double& ds, double& dds) const {
    const double ta = accel_time_s, T = duration_s, acc = peak_rate / ta;
    if (t <= ta) {
      s = 0.5 * acc * t * t, ds = acc * t, dds = acc;
    } else if (t < T - ta) {
      s = 0.5 * acc * ta * ta + peak_rate * (t - ta), ds = peak_rate, dds = 0.0;
    } else {
      const double left = std::max(0.0, T - t);
      s = arc_m.back() - 0.5 * acc * left * left, ds = acc * left, dds = -acc;
    }
  }

  TrajectoryPoint sample(double t) const {
    double s, ds, dds;
    profile(t, s, ds, dds);
    s = std::clamp(s, 0.0, arc_m.back());
    size_t k = 1;
    while (k + 1 < arc_m.size() && arc_m[k] < s) ++k;
    const double length = arc_m[k] - arc_m[k - 1];
    const double f = length > 0.0 ? (s - arc_m[k - 1]) / length : 1.0;
    TrajectoryPoint point;
    point.time_s = t;
    for (int j = 0; j < kArmDof; ++j) {
      const double d = waypoints[k][j] - waypoints[k - 1][j];
      const double unit = length > 0.0 ? d / length : 0.0;
      point.positions[j] = waypoints[k - 1][j] + f * d;
      point.velocities[j] = ds * unit;
      point.accelerations[j] = dds * unit;
    }
    return point;
  }
};

std::vector<Run> splitIntoRuns(const std::vector<JointValues>& path) {
  std::vector<Run> runs;
  Run current;
  current.waypoints.push_back(path.front());
  Eigen::Matrix<double, kArmDof, 1> previous = Eigen::Matrix<double, kArmDof, 1>::Zero();
  for (size_t k = 1; k < path.size(); ++k) {
    Eigen::Matrix<double, kArmDof, 1> direction;
    for (int j = 0; j < kArmDof; ++j) direction[j] = path[k][j] - path[k - 1][j];
    if (direction.norm() <= 1e-12) continue;
    direction.normalize();
    if (current.waypoints.size() > 1 && previous.dot(direction) < kSmoothCornerCosine) {
      runs.push_back(current);
      current.waypoints.assign(1, path[k - 1]);
    }
    current.waypoints.push_back(path[k]);
    previous = direction;
  }
  if (current.waypoints.size() > 1) runs.push_back(current);
  return runs;
}

}  // namespace

double segmentDuration(const JointValues& a, const JointValues& b,
                       const std::array<JointLimit, kArmDof>& limits) {
  Run run;
  run.waypoints = {a, b};
  run.plan(limits);
  return run.duration_s;
}

std::vector<TrajectoryPoint> timeParameterize(const std::vector<JointValues>& path,
                                              const std::array<JointLimit, kArmDof>& limits,
                                              double sample_period_s) {
  if (!(sample_period_s > 0.0)) throw InputError("the trajectory sample period must be > 0");
  for (const auto& limit : limits) {
    if (!(limit.velocity_rad_s > 0.0) || !(limit.acceleration_rad_s2 > 0.0)) {
      throw InputError("every joint needs positive velocity and acceleration limits");
    }
  }
  std::vector<TrajectoryPoint> points;
  if (path.empty()) return points;
  TrajectoryPoint first;
  first.positions = path.front();
  points.push_back(first);
  double start_s = 0.0;
  for (Run& run : splitIntoRuns(path)) {
    run.plan(limits);
    if (run.duration_s <= 0.0) continue;
    const int samples = std::max(1, static_cast<int>(std::ceil(run.duration_s / sample_period_s)));
    for (int i = 1; i <= samples; ++i) {
      TrajectoryPoint point = run.sample(run.duration_s * i / samples);
      if (i == samples) {  // exactly at rest on the run's last waypoint
        point.positions = run.waypoints.back();
        point.velocities.fill(0.0);
        point.accelerations.fill(0.0);
      }
      point.time_s += start_s;
      points.push_back(point);
    }
    start_s += run.duration_s;
  }
  return points;
}

}  // namespace shoring_arm
