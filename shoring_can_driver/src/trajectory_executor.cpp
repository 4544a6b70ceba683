#include "shoring_can_driver/trajectory_executor.h"

#include <cmath>
#include <set>
#include <sstream>

#include "shoring_can_driver/logging.h"

namespace shoring_can_driver {

using Phase = TrajectoryStatus::Phase;

TrajectoryExecutor::TrajectoryExecutor(DriveChain& chain, TrajectoryDefaults defaults)
    : chain_(chain), defaults_(defaults) {
  chain_.setSetpointSource([this](std::chrono::steady_clock::time_point t,
                                  std::vector<double>& targets) { return onSync(t, targets); });
  chain_.addFaultListener([this](const std::string& cause) { onFault(cause); });
}

bool TrajectoryExecutor::validate(const TrajectoryGoal& goal, TrajectoryError* error,
                                  std::string* message) const {
  auto fail = [&](TrajectoryError code, const std::string& text) {
    *error = code;
    *message = text;
    return false;
  };
  if (chain_.state() != ChainState::kReady) {
    const std::string cause = chain_.faultCause();
    return fail(TrajectoryError::kInvalidGoal,
                std::string("the arm is not ready, it is in state '") +
                    chainStateName(chain_.state()) + "'" +
                    (cause.empty() ? "" : " (" + cause + ")") + ": call recover or init first");
  }
  if (goal.joint_names.empty()) return fail(TrajectoryError::kInvalidJoints, "no joint names");
  std::set<std::string> seen;
  for (const auto& name : goal.joint_names) {
    if (chain_.indexOf(name) < 0) {
      std::string known;
      for (const auto& d : chain_.config().drives) known += (known.empty() ? "" : ", ") + d.name;
      return fail(TrajectoryError::kInvalidJoints,
                  "unknown joint '" + name + "' (this controller has " + known + ")");
    }
    if (!seen.insert(name).second) {
      return fail(TrajectoryError::kInvalidJoints, "joint '" + name + "' named twice");
    }
  }
  if (goal.points.empty()) return fail(TrajectoryError::kInvalidGoal, "trajectory has no points");
  if (!std::isfinite(goal.goal_time_tolerance_s)) {
    return fail(TrajectoryError::kInvalidGoal, "goal_time_tolerance is not finite");
  }
  for (const auto* tolerances : {&goal.path_tolerance_rad, &goal.goal_tolerance_rad}) {
    for (const auto& [name, value] : *tolerances) {
      if (!std::isfinite(value)) {
        return fail(TrajectoryError::kInvalidGoal,
                    std::string(tolerances == &goal.path_tolerance_rad ? "path" : "goal") +
                        " tolerance of '" + name + "' is not finite");
      }
    }
  }
  const size_t n = goal.joint_names.size();
  double previous_t = -1.0;
  for (size_t i = 0; i < goal.points.size(); ++i) {
    const auto& p = goal.points[i];
    const std::string at = "point " + std::to_string(i);
    if (p.positions.size() != n) {
      return fail(TrajectoryError::kInvalidGoal, at + " has " + std::to_string(p.positions.size()) +
                                                     " positions for " + std::to_string(n) +
                                                     " joints");
    }
    if (!p.velocities.empty() && p.velocities.size() != n) {
      return fail(TrajectoryError::kInvalidGoal,
                  at + " has " + std::to_string(p.velocities.size()) + " velocities for " +
                      std::to_string(n) + " joints");
    }
    if (!std::isfinite(p.time_from_start_s) || p.time_from_start_s <= previous_t ||
        (i == 0 && p.time_from_start_s < 0)) {
      return fail(TrajectoryError::kInvalidGoal,
                  at + ": time_from_start must increase strictly (got " +
                      std::to_string(p.time_from_start_s) + " s after " +
                      std::to_string(previous_t) + " s)");
    }
    previous_t = p.time_from_start_s;
    for (size_t j = 0; j < n; ++j) {
      const auto& c = *chain_.config().find(goal.joint_names[j]);
      const double q = p.positions[j];
      if (!std::isfinite(q) || q < c.min_position_rad || q > c.max_position_rad) {
        std::ostringstream text;
        text << at << ": " << c.name << " at " << q << " rad is outside its limits ["
             << c.min_position_rad << ", " << c.max_position_rad << "]";
        return fail(TrajectoryError::kInvalidGoal, text.str());
      }
      if (!p.velocities.empty() && !(std::fabs(p.velocities[j]) <= c.max_velocity_rad_s * 1.001)) {
        std::ostringstream text;
        text << at << ": " << c.name << " velocity " << p.velocities[j]
             << " rad/s exceeds its limit " << c.max_velocity_rad_s << " rad/s";
        return fail(TrajectoryError::kInvalidGoal, text.str());
      }
    }
  }
  return true;
}

uint64_t TrajectoryExecutor::start(const TrajectoryGoal& goal, TrajectoryError* error,
                                   std::string* message) {
  if (!validate(goal, error, message)) return 0;
  // Segment speeds, from the current position to the first point included.
  std::vector<TrajectoryPoint> points;
  TrajectoryPoint now;
  std::vector<int> index;
  for (const auto& name : goal.joint_names) {
    index.push_back(chain_.indexOf(name));
    now.positions.push_back(chain_.drive(size_t(index.back())).positionRad());
  }
  if (goal.points.front().time_from_start_s > 0) {
    if (!goal.points.front().velocities.empty()) now.velocities.assign(index.size(), 0.0);
    points.push_back(now);
  }
  points.insert(points.end(), goal.points.begin(), goal.points.end());
  for (size_t i = 1; i < points.size(); ++i) {
    const double dt = points[i].time_from_start_s - points[i - 1].time_from_start_s;
    for (size_t j = 0; j < index.size(); ++j) {
      const auto& c = chain_.drive(size_t(index[j])).config();
      const double v = std::fabs(points[i].positions[j] - points[i - 1].positions[j]) / dt;
      if (!(v <= c.max_velocity_rad_s * 1.001)) {
        std::ostringstream text;
        text << "segment to point " << (goal.points.front().time_from_start_s > 0 ? i - 1 : i)
             << " needs " << v << " rad/s on " << c.name << " (limit " << c.max_velocity_rad_s
             << " rad/s)";
        *error = TrajectoryError::kInvalidGoal;
        *message = text.str();
        return 0;
      }
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (goal_ && status_.phase == Phase::kActive) {
    SCD_INFO("trajectory " << status_.goal_id << " preempted by a new goal");
  }
  goal_ = goal;
  joint_index_ = index;
  points_ = points;
  const auto zero = std::chrono::steady_clock::time_point{};
  started_ = goal.start_time == zero ? std::chrono::steady_clock::now() : goal.start_time;
  status_ = TrajectoryStatus();
  status_.phase = Phase::kActive;
  status_.goal_id = next_id_++;
  status_.joint_names = goal.joint_names;
  return status_.goal_id;
}

void TrajectoryExecutor::cancel(uint64_t goal_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!goal_ || status_.goal_id != goal_id || status_.phase != Phase::kActive) return;
  for (int i : joint_index_) chain_.drive(size_t(i)).holdPosition();
  status_.phase = Phase::kPreempted;
  status_.message = "canceled";
  goal_.reset();
}

TrajectoryStatus TrajectoryExecutor::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

void TrajectoryExecutor::onFault(const std::string& cause) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!goal_ || status_.phase != Phase::kActive) return;
  status_.phase = Phase::kAborted;
  status_.error = TrajectoryError::kPathToleranceViolated;
  status_.hardware_fault = true;
  status_.message = kHardwareFaultPrefix + cause;
  goal_.reset();
}

double TrajectoryExecutor::tolerance(const std::map<std::string, double>& given,
                                     const std::string& joint, double fallback) const {
  auto it = given.find(joint);
  if (it == given.end() || it->second == 0.0) return fallback;
  return it->second;
}

void TrajectoryExecutor::sample(const std::vector<TrajectoryPoint>& points, double t,
                                std::vector<double>* positions, std::vector<double>* velocities) {
  const size_t n = points.front().positions.size();
  positions->assign(n, 0.0);
  velocities->assign(n, 0.0);
  if (t <= points.front().time_from_start_s) {
    *positions = points.front().positions;
    return;
  }
  if (t >= points.back().time_from_start_s) {
    *positions = points.back().positions;
    if (!points.back().velocities.empty()) *velocities = points.back().velocities;
    return;
  }
  size_t i = 0;
  while (points[i + 1].time_from_start_s < t) ++i;
  const auto& a = points[i];
  const auto& b = points[i + 1];
  const double h = b.time_from_start_s - a.time_from_start_s;
  const double s = (t - a.time_from_start_s) / h;
  const bool hermite = !a.velocities.empty() && !b.velocities.empty();
  for (size_t j = 0; j < n; ++j) {
    const double p0 = a.positions[j], p1 = b.positions[j];
    if (!hermite) {
      (*positions)[j] = p0 + s * (p1 - p0);
      (*velocities)[j] = (p1 - p0) / h;
      continue;
    }
    const double m0 = a.velocities[j] * h, m1 = b.velocities[j] * h;
    const double s2 = s * s, s3 = s2 * s;
    (*positions)[j] = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 +
                      (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
    (*velocities)[j] = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 +
                        (3 * s2 - 2 * s) * m1) /
                       h;
  }
}

bool TrajectoryExecutor::onSync(std::chrono::steady_clock::time_point sync_time,
                                std::vector<double>& targets) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!goal_ || status_.phase != Phase::kActive) return false;
  const double period_s = std::chrono::duration<double>(chain_.config().sync_period).count();
  const double t = std::chrono::duration<double>(sync_time - started_).count();
  if (t < -period_s) return false;  // not started yet: hold
  std::vector<double> desired_now, velocity_now, desired_next, velocity_next;
  sample(points_, t, &desired_now, &velocity_now);
  sample(points_, t + period_s, &desired_next, &velocity_next);
  // The set-point sent now is applied at this SYNC and reached one period later.
  for (size_t j = 0; j < joint_index_.size(); ++j)
    targets[size_t(joint_index_[j])] = desired_next[j];
  status_.time_s = t;
  status_.desired = desired_now;
  status_.desired_velocity = velocity_now;
  status_.actual.resize(joint_index_.size());
  status_.error_rad.resize(joint_index_.size());
  for (size_t j = 0; j < joint_index_.size(); ++j) {
    status_.actual[j] = chain_.drive(size_t(joint_index_[j])).positionRad();
    status_.error_rad[j] = desired_now[j] - status_.actual[j];
  }
  const double end_s = points_.back().time_from_start_s;
  if (t <= end_s) {
    for (size_t j = 0; j < joint_index_.size(); ++j) {
      const std::string& name = goal_->joint_names[j];
      const double tol = tolerance(goal_->path_tolerance_rad, name, defaults_.path_tolerance_rad);
      if (tol > 0 && std::fabs(status_.error_rad[j]) > tol) {
        std::ostringstream text;
        text << "path tolerance violated: " << name << " is " << status_.error_rad[j]
             << " rad off the trajectory at t=" << t << " s (tolerance " << tol << " rad)";
        status_.phase = Phase::kAborted;
        status_.error = TrajectoryError::kPathToleranceViolated;
        status_.message = text.str();
        for (size_t k = 0; k < joint_index_.size(); ++k)
          targets[size_t(joint_index_[k])] = status_.actual[k];
        goal_.reset();
        return true;
      }
    }
    return true;
  }
  // Past the end: wait for every joint to settle within its goal tolerance.
  std::string worst;
  for (size_t j = 0; j < joint_index_.size(); ++j) {
    const std::string& name = goal_->joint_names[j];
    const double tol = tolerance(goal_->goal_tolerance_rad, name, defaults_.goal_tolerance_rad);
    const double err = points_.back().positions[j] - status_.actual[j];
    if (tol > 0 && std::fabs(err) > tol) {
      std::ostringstream text;
      text << name << " is " << err << " rad from its goal (tolerance " << tol << " rad)";
      worst = text.str();
      break;
    }
  }
  if (worst.empty()) {
    status_.phase = Phase::kSucceeded;
    status_.error = TrajectoryError::kSuccessful;
    status_.message = "";
    goal_.reset();
    return true;
  }
  const double late_s = goal_->goal_time_tolerance_s != 0.0 ? goal_->goal_time_tolerance_s
                                                            : defaults_.goal_time_tolerance_s;
  if (late_s >= 0 && t > end_s + late_s) {
    status_.phase = Phase::kAborted;
    status_.error = TrajectoryError::kGoalToleranceViolated;
    status_.message =
        "goal tolerance violated " + std::to_string(late_s) + " s after the end: " + worst;
    goal_.reset();
  }
  return true;
}

}  // namespace shoring_can_driver
