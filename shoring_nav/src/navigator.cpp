#include "shoring_nav/navigator.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "shoring_nav/log.h"

namespace shoring_nav {

const char* navStateName(NavState state) {
  switch (state) {
    case NavState::kIdle:
      return "IDLE";
    case NavState::kPlanning:
      return "PLANNING";
    case NavState::kControlling:
      return "CONTROLLING";
    case NavState::kClearing:
      return "CLEARING";
  }
  return "?";
}

const char* recoveryName(RecoveryBehavior behavior) {
  switch (behavior) {
    case RecoveryBehavior::kConservativeReset:
      return "conservative_reset";
    case RecoveryBehavior::kBackOut:
      return "back_out_recovery";
    case RecoveryBehavior::kRotate:
      return "rotate_recovery";
    case RecoveryBehavior::kAggressiveReset:
      return "aggressive_reset";
  }
  return "?";
}

Navigator::Navigator(const NavigatorParams& params, LayeredCostmap& global_costmap,
                     LayeredCostmap& local_costmap, GlobalPlanner& planner,
                     LocalPlanner& controller)
    : params_(params),
      global_(global_costmap),
      local_(local_costmap),
      planner_(planner),
      controller_(controller) {
  if (params_.aggressive_reset_dist < 0.0) {
    params_.aggressive_reset_dist = 4.0 * local_.circumscribedRadius();
  }
}

void Navigator::fire(NavEvent event) {
  for (const NavTransition& t : kNavTransitions) {
    if (t.from == state_ && t.event == event) {
      std::ostringstream s;
      s << "navigator: transition " << t.number << ": " << navStateName(t.from) << " -> "
        << navStateName(t.to);
      log(LogLevel::kDebug, s.str());
      history_.push_back(t.number);
      state_ = t.to;
      return;
    }
  }
  // Events that have no transition from the current state are ignored (e.g. cancel when idle).
}

void Navigator::setGoal(const Pose2D& goal, double now_s) {
  goal_ = goal;
  fire(NavEvent::kGoalReceived);
  recovery_index_ = 0;
  rotating_ = false;
  planning_retries_ = 0;
  last_valid_plan_s_ = now_s;
  last_valid_control_s_ = now_s;
  last_oscillation_reset_s_ = now_s;
  last_plan_attempt_s_ = -1e9;
  oscillation_pose_ = {1e9, 1e9, 0.0};
  last_failure_.clear();
  via_index_ = -1;
  via_done_ = false;
}

void Navigator::cancel() {
  fire(NavEvent::kCancelled);
  plan_.clear();
  controller_.setPlan({});
}

bool Navigator::planNow(const Pose2D& pose, std::string& reason, PlanStatus* status) {
  const PlanResult result = planWithApproach(pose);
  if (status) *status = result.status;
  if (!result.found()) {
    reason = result.reason;
    return false;
  }
  plan_ = result.poses;
  sendPlanToController(plan_frame_, true);
  return true;
}

void Navigator::sendPlanToController(const Pose2D& local_from_global, bool new_plan) {
  plan_frame_ = local_from_global;
  std::vector<Pose2D> local;
  local.reserve(plan_.size());
  const std::size_t n = via_index_ >= 0 && via_index_ < long(plan_.size())
                            ? std::size_t(via_index_) + 1
                            : plan_.size();  // up to the run's start, or all of it
  for (std::size_t k = 0; k < n; ++k) local.push_back(compose(local_from_global, plan_[k]));
  controller_.setPlan(local, !new_plan);
}

NavOutput Navigator::step(double now_s, const Pose2D& pose, const Twist2D& velocity,
                          const Pose2D& local_from_global) {
  const Pose2D local_pose = compose(local_from_global, pose);
  if (!plan_.empty() &&
      (distance(local_from_global, plan_frame_) > 1e-3 ||
       std::abs(normalizeAngle(local_from_global.yaw - plan_frame_.yaw)) > 1e-4)) {
    sendPlanToController(local_from_global, false);  // localization moved the frames
  }
  plan_frame_ = local_from_global;
  local_.updateOrigin(local_pose.x, local_pose.y);
  local_.update();
  global_.update();
  NavOutput out;
  out.status = state_ == NavState::kIdle ? NavStatus::kIdle : NavStatus::kActive;
  if (state_ == NavState::kIdle) return out;

  if (distance(pose, oscillation_pose_) >= params_.oscillation_distance) {
    last_oscillation_reset_s_ = now_s;
    oscillation_pose_ = pose;
  }

  switch (state_) {
    case NavState::kIdle:
      return out;
    case NavState::kPlanning: {
      std::string reason;
      last_plan_attempt_s_ = now_s;
      if (planNow(pose, reason)) {
        planning_retries_ = 0;
        last_valid_plan_s_ = now_s;
        last_valid_control_s_ = now_s;
        out.new_plan = true;
        fire(NavEvent::kPlanFound);
        return out;
      }
      ++planning_retries_;
      last_failure_ = "no global plan: " + reason;
      out.message = last_failure_;
      if (now_s > last_valid_plan_s_ + params_.planner_patience ||
          (params_.max_planning_retries >= 0 && planning_retries_ > params_.max_planning_retries)) {
        log(LogLevel::kWarn, "navigator: " + last_failure_ + "; running recovery behaviours");
        fire(NavEvent::kPlanningFailed);
      }
      return out;
    }
    case NavState::kControlling: {
      if (params_.planner_frequency > 0.0 &&
          now_s - last_plan_attempt_s_ >= 1.0 / params_.planner_frequency) {
        std::string reason;
        last_plan_attempt_s_ = now_s;
        PlanStatus status = PlanStatus::kFound;
        if (planNow(pose, reason, &status)) {
          out.new_plan = true;
          last_valid_plan_s_ = now_s;
        } else if (status == PlanStatus::kGoalInObstacle) {
          // An obstacle seen on the way covers the goal: following the old plan would drive
          // the base up to it and wedge it there (a box appearing on a tower position).
          last_failure_ = "no global plan: " + reason;
          log(LogLevel::kWarn,
              "navigator: " + last_failure_ + "; stopping and running recovery behaviours");
          last_valid_plan_s_ = now_s;
          fire(NavEvent::kPlanningFailed);
          return out;
        } else {
          log(LogLevel::kWarn, "navigator: replanning failed, keeping the old plan: " + reason);
        }
      }
      passVia(pose);
      if (via_index_ >= 0 && params_.oscillation_timeout > 0.0 &&
          now_s - last_oscillation_reset_s_ > 0.5 * params_.oscillation_timeout) {
        // No way onto the run (an obstacle beside its start leaves no room to turn onto it):
        // drive to the goal itself, before the oscillation timeout would abort the goal.
        log(LogLevel::kWarn,
            "navigator: the start of the straight run to the goal is out of "
            "reach; driving to the goal directly");
        via_index_ = -1;
        via_done_ = true;
        last_oscillation_reset_s_ = now_s;
        std::string reason;
        planNow(pose, reason);
      }
      if (via_index_ < 0 && controller_.isGoalReached(local_pose)) {
        if (!standsStill(velocity)) return out;  // zero command: braking at the goal
        fire(NavEvent::kGoalReached);
        out.status = NavStatus::kSucceeded;
        out.message = "goal reached";
        plan_.clear();
        return out;
      }
      if (params_.oscillation_timeout > 0.0 &&
          now_s - last_oscillation_reset_s_ > params_.oscillation_timeout) {
        last_failure_ = "the robot is oscillating: it moved less than " +
                        std::to_string(params_.oscillation_distance) + " m in " +
                        std::to_string(params_.oscillation_timeout) + " s";
        log(LogLevel::kWarn, "navigator: " + last_failure_);
        fire(NavEvent::kOscillation);
        return out;
      }
      const LocalPlanResult r = controller_.computeVelocity(
          local_.costmap(), local_.params().footprint, local_pose, velocity);
      if (r.valid) {
        last_valid_control_s_ = now_s;
        out.cmd = r.cmd;
        return out;
      }
      last_failure_ = "no valid velocity command: " + r.reason;
      out.message = last_failure_;
      if (now_s > last_valid_control_s_ + params_.controller_patience) {
        log(LogLevel::kWarn, "navigator: " + last_failure_ + "; running recovery behaviours");
        fire(NavEvent::kControlTimedOut);
      } else {
        last_valid_plan_s_ = now_s;
        planning_retries_ = 0;
        fire(NavEvent::kControlFailed);
      }
      return out;
    }
    case NavState::kClearing:
      return runRecovery(now_s, pose, local_pose);
  }
  return out;
}

PlanResult Navigator::planWithApproach(const Pose2D& pose) {
  via_index_ = -1;
  const double d = via_done_ ? 0.0 : params_.goal_approach_distance;
  const Costmap2D& costmap = global_.costmap();
  if (d > 0.0) {
    const Pose2D pre{goal_.x - d * std::cos(goal_.yaw), goal_.y - d * std::sin(goal_.yaw),
                     goal_.yaw};
    // Already on the run (behind the goal, near its line, facing along it): no detour.
    const double along =
        (pose.x - pre.x) * std::cos(goal_.yaw) + (pose.y - pre.y) * std::sin(goal_.yaw);
    const double across =
        std::abs(-(pose.x - pre.x) * std::sin(goal_.yaw) + (pose.y - pre.y) * std::cos(goal_.yaw));
    const bool on_run = along >= -0.05 && along <= d && across <= 0.1 &&
                        std::abs(normalizeAngle(pose.yaw - goal_.yaw)) <= 0.5;
    const Polygon& footprint = global_.params().footprint;
    const int n = std::max(1, int(std::ceil(d / 0.05)));
    std::vector<Pose2D> run;
    bool free = true;
    for (int k = 0; k <= n && free; ++k) {
      const Pose2D p{pre.x + d * k / n * std::cos(goal_.yaw),
                     pre.y + d * k / n * std::sin(goal_.yaw), goal_.yaw};
      free = footprintCost(costmap, footprint, p) >= 0.0;
      run.push_back(p);
    }
    if (on_run) via_done_ = true;
    if (free && !on_run) {
      PlanResult result = planFromFreeStart(pose, pre);
      if (result.found()) {
        via_index_ = long(result.poses.size()) - 1;
        result.poses.insert(result.poses.end(), run.begin() + 1, run.end());
        return result;
      }
    }
  }
  return planFromFreeStart(pose, goal_);
}

PlanResult Navigator::planFromFreeStart(const Pose2D& pose, const Pose2D& goal) {
  return shoring_nav::planFromFreeStart(planner_, global_.costmap(), pose, goal);
}

PlanResult planFromFreeStart(GlobalPlanner& planner, const Costmap2D& costmap, const Pose2D& pose,
                             const Pose2D& goal, double tolerance_m) {
  PlanResult result = planner.makePlan(costmap, pose, goal, tolerance_m);
  if (result.status != PlanStatus::kStartInObstacle) return result;
  // The base stands in the inflated margin of an obstacle (the local planner's finer costmap
  // let it pass a corner closer than the global one allows): plan from the nearest cell
  // outside it, at most 0.3 m away, as global_planner clears the robot's own cell.
  unsigned mx, my;
  if (!costmap.worldToMap(pose.x, pose.y, mx, my)) return result;
  const int reach = int(std::ceil(0.3 / costmap.resolution()));
  double best = std::numeric_limits<double>::max();
  Pose2D start = pose;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const int x = int(mx) + dx, y = int(my) + dy;
      if (x < 0 || y < 0 || x >= int(costmap.width()) || y >= int(costmap.height())) continue;
      if (costmap.cost(x, y) >= costs::kInscribed) continue;
      const double d = std::hypot(dx, dy) * costmap.resolution();
      if (d < best && d <= 0.3) {
        best = d;
        start = {costmap.originX() + (x + 0.5) * costmap.resolution(),
                 costmap.originY() + (y + 0.5) * costmap.resolution(), pose.yaw};
      }
    }
  }
  if (best > 0.3) return result;
  PlanResult moved = planner.makePlan(costmap, start, goal, tolerance_m);
  if (!moved.found()) return result;
  moved.poses.insert(moved.poses.begin(), pose);
  return moved;
}

void Navigator::passVia(const Pose2D& pose) {
  // The start of the run is a waypoint: near it and about facing along the run is enough.
  if (via_index_ < 0 || via_index_ >= long(plan_.size())) return;
  const Pose2D& via = plan_[via_index_];
  if (distance(pose, via) <= 0.15 && std::abs(normalizeAngle(pose.yaw - via.yaw)) <= 0.35) {
    via_index_ = -1;
    via_done_ = true;
    sendPlanToController(plan_frame_, true);
  }
}

bool Navigator::standsStill(const Twist2D& velocity) const {
  if (params_.goal_stop_vel <= 0.0 && params_.goal_stop_vel_theta <= 0.0) return true;
  return std::abs(velocity.v) <= params_.goal_stop_vel &&
         std::abs(velocity.w) <= params_.goal_stop_vel_theta;
}

NavOutput Navigator::runRecovery(double now_s, const Pose2D& pose, const Pose2D& local_pose) {
  NavOutput out;
  out.status = NavStatus::kActive;
  constexpr std::size_t kCount = sizeof(kRecoverySequence) / sizeof(kRecoverySequence[0]);
  auto skipped = [&](RecoveryBehavior b) {
    return (b == RecoveryBehavior::kRotate && !params_.clearing_rotation_allowed) ||
           (b == RecoveryBehavior::kBackOut && params_.backout_distance_m <= 0.0);
  };
  while (recovery_index_ < kCount && skipped(kRecoverySequence[recovery_index_])) {
    ++recovery_index_;
  }
  if (!params_.recovery_behavior_enabled || recovery_index_ >= kCount) {
    fire(NavEvent::kRecoveriesExhausted);
    out.status = NavStatus::kAborted;
    out.message = "aborted after all recovery behaviours: " + last_failure_;
    plan_.clear();
    return out;
  }
  const RecoveryBehavior behavior = kRecoverySequence[recovery_index_];
  auto finish = [&]() {
    log(LogLevel::kInfo, std::string("navigator: recovery ") + recoveryName(behavior) + " done");
    recoveries_run_.push_back(behavior);
    ++recovery_index_;
    rotating_ = false;
    last_oscillation_reset_s_ = now_s;
    last_valid_plan_s_ = now_s;
    planning_retries_ = 0;
    fire(NavEvent::kRecoveryDone);
  };
  if (behavior == RecoveryBehavior::kConservativeReset ||
      behavior == RecoveryBehavior::kAggressiveReset) {
    const double dist = behavior == RecoveryBehavior::kConservativeReset
                            ? params_.conservative_reset_dist
                            : params_.aggressive_reset_dist;
    global_.clearObstaclesOutside(pose.x, pose.y, dist);
    local_.clearObstaclesOutside(local_pose.x, local_pose.y, dist);
    finish();
    return out;
  }
  if (!rotating_) {
    rotating_ = true;
    rotated_rad_ = 0.0;
    last_yaw_ = pose.yaw;
    recovery_started_s_ = now_s;
    backout_start_ = local_pose;
    backout_direction_ = 0;
  }
  if (now_s - recovery_started_s_ > params_.recovery_time_limit_s) {
    std::ostringstream text;
    text << "navigator: recovery " << recoveryName(behavior) << " stopped after "
         << params_.recovery_time_limit_s << " s (recovery_time_limit_s), ";
    if (behavior == RecoveryBehavior::kRotate) {
      text << rotated_rad_ << " rad turned";
    } else {
      text << distance(local_pose, backout_start_) << " m driven";
    }
    log(LogLevel::kWarn, text.str());
    finish();
    return out;
  }
  if (behavior == RecoveryBehavior::kBackOut) {
    if (backOut(local_pose, out)) finish();
    return out;
  }
  rotated_rad_ += std::abs(normalizeAngle(pose.yaw - last_yaw_));
  last_yaw_ = pose.yaw;
  Pose2D next = local_pose;
  next.yaw += params_.rotate_speed * params_.controller_period * 4;
  if (rotated_rad_ >= 2.0 * M_PI - 0.05 ||
      footprintEdgeCost(local_.costmap(), local_.params().footprint, next) < 0.0) {
    finish();
    return out;
  }
  out.cmd = {0.0, params_.rotate_speed};
  return out;
}

bool Navigator::straightRunFree(const Pose2D& local_pose, int direction) const {
  // The footprint's outline along the next backout_check_distance_m, in steps of half a cell
  // (the outline only: a base wedged with its centre in an obstacle's inscribed margin must
  // be able to leave it).
  const Costmap2D& costmap = local_.costmap();
  const double d = params_.backout_check_distance_m;
  const int n = std::max(1, int(std::ceil(d / (0.5 * costmap.resolution()))));
  for (int k = 1; k <= n; ++k) {
    const double s = direction * d * k / n;
    const Pose2D p{local_pose.x + s * std::cos(local_pose.yaw),
                   local_pose.y + s * std::sin(local_pose.yaw), local_pose.yaw};
    if (footprintEdgeCost(costmap, local_.params().footprint, p) < 0.0) return false;
  }
  return true;
}

bool Navigator::backOut(const Pose2D& local_pose, NavOutput& out) {
  const double driven = distance(local_pose, backout_start_);
  if (driven >= params_.backout_distance_m) return true;
  if (backout_direction_ == 0) {
    backout_direction_ =
        straightRunFree(local_pose, -1) ? -1 : (straightRunFree(local_pose, 1) ? 1 : 0);
    if (backout_direction_ == 0) {
      log(LogLevel::kWarn, "navigator: back-out recovery: blocked both backwards and forwards");
      return true;
    }
    std::ostringstream text;
    text << "navigator: back-out recovery: driving " << params_.backout_distance_m << " m "
         << (backout_direction_ < 0 ? "backwards" : "forwards (blocked behind)");
    log(LogLevel::kInfo, text.str());
  } else if (!straightRunFree(local_pose, backout_direction_)) {
    std::ostringstream text;
    text << "navigator: back-out recovery: blocked after " << driven << " m";
    log(LogLevel::kInfo, text.str());
    return true;
  }
  out.cmd = {backout_direction_ * params_.backout_speed_mps, 0.0};
  return false;
}

}  // namespace shoring_nav
