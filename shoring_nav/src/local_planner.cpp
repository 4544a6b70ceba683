#include "shoring_nav/local_planner.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

namespace shoring_nav {

namespace {
bool blocking(uint8_t c) { return c >= costs::kInscribed; }  // lethal, inscribed or unknown
}  // namespace

double footprintEdgeCost(const Costmap2D& costmap, const Polygon& footprint, const Pose2D& pose) {
  double worst = 0.0;
  const Polygon p = transformFootprint(footprint, pose);
  for (std::size_t k = 0; k < p.size(); ++k) {
    int ax, ay, bx, by;
    costmap.worldToMapNoBounds(p[k].x, p[k].y, ax, ay);
    costmap.worldToMapNoBounds(p[(k + 1) % p.size()].x, p[(k + 1) % p.size()].y, bx, by);
    bool off_map = false, hit = false;
    traceLine(ax, ay, bx, by, [&](int x, int y) {
      if (x < 0 || y < 0 || x >= int(costmap.width()) || y >= int(costmap.height())) {
        off_map = true;
        return false;
      }
      const uint8_t c = costmap.cost(x, y);
      if (c == costs::kLethal) {
        hit = true;
        return false;
      }
      if (c != costs::kNoInformation) worst = std::max(worst, double(c));
      return true;
    });
    if (hit) return -1.0;
    if (off_map) return -2.0;
  }
  return worst;
}

double footprintCost(const Costmap2D& costmap, const Polygon& footprint, const Pose2D& pose) {
  unsigned mx, my;
  if (!costmap.worldToMap(pose.x, pose.y, mx, my)) return -2.0;
  const uint8_t centre = costmap.cost(mx, my);
  if (centre == costs::kLethal || centre == costs::kInscribed) return -1.0;
  const double edges = footprintEdgeCost(costmap, footprint, pose);
  if (edges < 0.0) return edges;
  return std::max(edges, centre == costs::kNoInformation ? 0.0 : double(centre));
}

LocalPlanner::LocalPlanner(const LocalPlannerParams& params) : params_(params) {}

void LocalPlanner::setPlan(const std::vector<Pose2D>& plan, bool keep_state) {
  plan_ = plan;
  if (!keep_state) last_rotation_sign_ = 0;
  // move_base replans about once a second: a new plan to the same goal keeps the goal state;
  // a plan in a new frame (keep_state) is the same goal moved.
  if (plan_.empty()) {
    resetGoalState();
  } else if (keep_state) {
    goal_ = plan_.back();
  } else if (distance(plan_.back(), goal_) > 0.01 ||
             std::abs(normalizeAngle(plan_.back().yaw - goal_.yaw)) > 0.01) {
    resetGoalState();
    goal_ = plan_.back();
  }
}

void LocalPlanner::resetGoalState() {
  goal_ = {1e9, 1e9, 0.0};
  position_latched_ = false;
  approach_direction_ = 0;
}

bool LocalPlanner::isPositionReached(const Pose2D& pose) const {
  if (plan_.empty()) return false;
  const double d = distance(pose, plan_.back());
  if (params_.latch_xy_goal_tolerance && position_latched_) {
    return d <= 3.0 * params_.xy_goal_tolerance;
  }
  return d <= params_.xy_goal_tolerance;
}

bool LocalPlanner::isGoalReached(const Pose2D& pose) const {
  return isPositionReached(pose) &&
         std::abs(normalizeAngle(pose.yaw - plan_.back().yaw)) <= params_.yaw_goal_tolerance;
}

void LocalPlanner::computeDistanceGrids(const Costmap2D& costmap, const Pose2D& pose) {
  // Breadth-first distances (8-connected, metres) through non-blocking cells, from the path
  // cells inside the window and from the last of them (the local goal).
  const int w = costmap.width(), h = costmap.height();
  const double res = costmap.resolution();
  std::vector<uint32_t> path_cells;
  // The plan from its point nearest to the robot on, as long as it stays in the window.
  std::size_t nearest = 0;
  double best = std::numeric_limits<double>::max();
  for (std::size_t k = 0; k < plan_.size(); ++k) {
    const double d = distance(plan_[k], pose);
    if (d < best) best = d, nearest = k;
  }
  for (std::size_t k = nearest; k + 1 < plan_.size() || k == nearest; ++k) {
    // Densify each segment to cell steps.
    const Pose2D& a = plan_[k];
    const Pose2D& b = plan_[std::min(k + 1, plan_.size() - 1)];
    const int steps = std::max(1, int(std::ceil(distance(a, b) / (res * 0.5))));
    bool left = false;
    for (int s = 0; s <= steps; ++s) {
      const double t = double(s) / steps;
      unsigned mx, my;
      if (!costmap.worldToMap(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), mx, my)) {
        left = true;
        break;
      }
      const uint32_t i = costmap.index(mx, my);
      if (path_cells.empty() || path_cells.back() != i) path_cells.push_back(i);
    }
    if (left || k + 1 >= plan_.size()) break;
  }
  auto propagate = [&](std::vector<float>& dist, const std::vector<uint32_t>& sources) {
    dist.assign(std::size_t(w) * h, -1.0f);
    // Dijkstra with 1 / sqrt(2) steps; a deque of buckets would be faster, the window is small.
    using Entry = std::pair<float, uint32_t>;
    std::vector<Entry> heap;
    for (uint32_t s : sources) {
      if (blocking(costmap.data()[s])) continue;
      dist[s] = 0.0f;
      heap.push_back({0.0f, s});
    }
    std::make_heap(heap.begin(), heap.end(), std::greater<Entry>());
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), std::greater<Entry>());
      const auto [d, i] = heap.back();
      heap.pop_back();
      if (d > dist[i]) continue;
      const int x = i % w, y = i / w;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if ((!dx && !dy) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const uint32_t j = uint32_t(ny) * w + nx;
          if (blocking(costmap.data()[j])) continue;
          const float nd = d + float(res * ((dx && dy) ? M_SQRT2 : 1.0));
          if (dist[j] < 0.0f || nd < dist[j]) {
            dist[j] = nd;
            heap.push_back({nd, j});
            std::push_heap(heap.begin(), heap.end(), std::greater<Entry>());
          }
        }
      }
    }
  };
  propagate(path_dist_, path_cells);
  // The local goal: the last path cell in the window that is not blocked.
  std::vector<uint32_t> goal;
  for (auto it = path_cells.rbegin(); it != path_cells.rend(); ++it) {
    if (!blocking(costmap.data()[*it])) {
      goal.push_back(*it);
      break;
    }
  }
  propagate(goal_dist_, goal);
}

double LocalPlanner::gridDistance(const Costmap2D& costmap, const std::vector<float>& grid,
                                  double x, double y) const {
  unsigned mx, my;
  if (!costmap.worldToMap(x, y, mx, my)) return -1.0;
  return grid[costmap.index(mx, my)];
}

double LocalPlanner::rollout(const Costmap2D& costmap, const Polygon& footprint, const Pose2D& pose,
                             const Twist2D& sample, std::vector<Pose2D>* trajectory) const {
  // Returns the highest footprint cost along the rollout, or < 0 when it collides.
  const double dist = std::abs(sample.v) * params_.sim_time;
  const double angle = std::abs(sample.w) * params_.sim_time;
  const int steps = std::max(1, int(std::ceil(std::max(dist / params_.sim_granularity,
                                                       angle / params_.angular_sim_granularity))));
  const double dt = params_.sim_time / steps;
  Pose2D p = pose;
  double worst = 0.0;
  if (trajectory) trajectory->clear();
  for (int s = 1; s <= steps; ++s) {
    p.x += sample.v * std::cos(p.yaw) * dt;
    p.y += sample.v * std::sin(p.yaw) * dt;
    p.yaw = normalizeAngle(p.yaw + sample.w * dt);
    const double c = footprintCost(costmap, footprint, p);
    if (c < 0.0) return c;
    worst = std::max(worst, c);
    if (trajectory) trajectory->push_back(p);
  }
  return worst;
}

LocalPlanResult LocalPlanner::rotateToGoal(const Costmap2D& costmap, const Polygon& footprint,
                                           const Pose2D& pose, const Twist2D& velocity) {
  LocalPlanResult result;
  // First stop, then turn towards the goal's yaw with a speed that can brake in time.
  if (std::abs(velocity.v) > 0.05) {
    const double v = std::copysign(
        std::max(0.0, std::abs(velocity.v) - params_.acc_lim_x * params_.sim_period), velocity.v);
    result.valid = true;
    result.cmd = {v, 0.0};
    return result;
  }
  const double error = normalizeAngle(plan_.back().yaw - pose.yaw);
  // The fastest turn that stops within `angle` when the base starts braking
  // command_latency_s after the command: w * latency + w^2 / (2 acc) = angle.
  const double acc = params_.acc_lim_theta, latency = params_.command_latency_s;
  const auto stopsWithin = [&](double angle) {
    return acc * (std::sqrt(latency * latency + 2.0 * angle / acc) - latency);
  };
  const double brake = stopsWithin(std::abs(error));
  double w = std::min({params_.max_vel_theta, brake,
                       std::abs(velocity.w) + params_.acc_lim_theta * params_.sim_period});
  // No slower than min_vel_theta (a real base barely turns slower), unless a base turning
  // that fast would overshoot the tolerance when it stops late.
  w = std::max(w, std::min(params_.min_vel_theta, stopsWithin(params_.yaw_goal_tolerance)));
  w = std::copysign(std::min(w, params_.max_vel_theta), error);
  Pose2D next = pose;
  next.yaw += w * params_.sim_period * 4;
  if (footprintCost(costmap, footprint, next) < 0.0) {
    result.reason = "rotating to the goal orientation would collide";
    return result;
  }
  result.valid = true;
  result.cmd = {0.0, w};
  return result;
}

Twist2D LocalPlanner::approachCommand(const Pose2D& pose, const Twist2D& velocity,
                                      int direction) const {
  // Polar pose controller (Siegwart, Nourbakhsh: Autonomous Mobile Robots, 3.6.2.4) with
  // gains that meet its strong stability condition k_alpha + 5/3 k_beta - 2/pi k_rho > 0.
  constexpr double kRho = 0.6, kAlpha = 2.0, kBeta = -0.8;
  constexpr double kMinVel = 0.03;  // m/s: slower than this a real base barely moves
  const Pose2D& goal = plan_.back();
  const double rho = distance(pose, goal);
  double alpha = normalizeAngle(std::atan2(goal.y - pose.y, goal.x - pose.x) - pose.yaw);
  if (direction < 0) alpha = normalizeAngle(alpha + M_PI);
  const double beta = normalizeAngle(-normalizeAngle(pose.yaw - goal.yaw) - alpha);
  // Turn towards the goal first: no forward speed while it lies more than 90 degrees aside.
  double v = kRho * rho * std::max(0.0, std::cos(alpha));
  v = std::min(v, params_.final_approach_max_vel);
  if (std::cos(alpha) > 0.7) v = std::max(v, kMinVel);
  double w = kAlpha * alpha + kBeta * beta;
  w = std::clamp(w, -params_.max_vel_theta, params_.max_vel_theta);
  // The acceleration limits, as the rollouts have them.
  const double dv = params_.acc_lim_x * params_.sim_period;
  const double dw = params_.acc_lim_theta * params_.sim_period;
  v = std::clamp(direction * v, velocity.v - dv, velocity.v + dv);
  w = std::clamp(w, velocity.w - dw, velocity.w + dw);
  if (std::abs(v) < 1e-3 && std::abs(w) < params_.min_vel_theta) {
    w = std::copysign(params_.min_vel_theta, w == 0.0 ? alpha : w);
  }
  return {v, w};
}

LocalPlanResult LocalPlanner::approachGoal(const Costmap2D& costmap, const Polygon& footprint,
                                           const Pose2D& pose, const Twist2D& velocity) {
  LocalPlanResult result;
  const Pose2D& goal = plan_.back();
  // The direction is chosen once per goal: switching near alpha = +-pi/2 would chatter.
  if (approach_direction_ == 0) {
    const double alpha = normalizeAngle(std::atan2(goal.y - pose.y, goal.x - pose.x) - pose.yaw);
    approach_direction_ = std::abs(alpha) <= M_PI / 2 ? 1 : -1;
  }
  result.cmd = approachCommand(pose, velocity, approach_direction_);
  // The controller's own way to the goal, closed loop, cycle by cycle, and the turn on the
  // spot to the goal's heading at its end: it drives only if all of it is free.
  Pose2D p = pose;
  Twist2D v = velocity;
  const double dt = params_.sim_period;
  const int cycles = int(std::ceil(4.0 * params_.sim_time / dt));
  bool arrived = false;
  for (int k = 0; k < cycles && !arrived; ++k) {
    const Twist2D cmd = k == 0 ? result.cmd : approachCommand(p, v, approach_direction_);
    const int steps = std::max(
        1, int(std::ceil(std::max(std::abs(cmd.v) * dt / params_.sim_granularity,
                                  std::abs(cmd.w) * dt / params_.angular_sim_granularity))));
    for (int s = 0; s < steps; ++s) {
      p.x += cmd.v * std::cos(p.yaw) * dt / steps;
      p.y += cmd.v * std::sin(p.yaw) * dt / steps;
      p.yaw = normalizeAngle(p.yaw + cmd.w * dt / steps);
      if (footprintCost(costmap, footprint, p) < 0.0) {
        result.valid = false;
        result.reason = "the final approach would collide";
        return result;
      }
    }
    result.trajectory.push_back(p);
    v = cmd;
    arrived = distance(p, goal) <= params_.xy_goal_tolerance;
  }
  if (arrived) {
    const double turn = normalizeAngle(goal.yaw - p.yaw);
    const int steps = int(std::ceil(std::abs(turn) / params_.angular_sim_granularity));
    for (int s = 1; s <= steps; ++s) {
      Pose2D q = p;
      q.yaw = normalizeAngle(p.yaw + turn * s / steps);
      if (footprintCost(costmap, footprint, q) < 0.0) {
        result.reason = "the turn to the goal's heading at the end of the approach would collide";
        return result;
      }
    }
  }
  result.valid = true;
  return result;
}

LocalPlanResult LocalPlanner::computeVelocity(const Costmap2D& costmap, const Polygon& footprint,
                                              const Pose2D& pose, const Twist2D& velocity) {
  LocalPlanResult result;
  if (plan_.empty()) {
    result.reason = "no global plan";
    return result;
  }
  if (isGoalReached(pose)) {
    result.valid = true;
    return result;
  }
  if (isPositionReached(pose)) {
    position_latched_ = params_.latch_xy_goal_tolerance;
    return rotateToGoal(costmap, footprint, pose, velocity);
  }
  position_latched_ = false;
  if (params_.final_approach_distance > 0.0 &&
      distance(pose, plan_.back()) <= params_.final_approach_distance) {
    LocalPlanResult approach = approachGoal(costmap, footprint, pose, velocity);
    if (approach.valid) return approach;
  }
  if (footprintCost(costmap, footprint, pose) == -2.0) {
    result.reason = "the robot is outside the local costmap";
    return result;
  }
  computeDistanceGrids(costmap, pose);
  if (last_rotation_sign_ != 0 &&
      (distance(pose, rotation_anchor_) > params_.oscillation_reset_dist ||
       std::abs(normalizeAngle(pose.yaw - rotation_anchor_.yaw)) >
           params_.oscillation_reset_angle)) {
    last_rotation_sign_ = 0;
  }
  const double dv = params_.acc_lim_x * params_.sim_period;
  const double dw = params_.acc_lim_theta * params_.sim_period;
  const double v_lo = std::max(params_.min_vel_x, velocity.v - dv);
  const double v_hi = std::min(params_.max_vel_x, velocity.v + dv);
  const double w_lo = std::max(-params_.max_vel_theta, velocity.w - dw);
  const double w_hi = std::min(params_.max_vel_theta, velocity.w + dw);
  const double goal_distance = distance(pose, plan_.back());
  const bool close_to_goal = goal_distance <= params_.forward_point_distance;
  const bool near_goal = goal_distance <= params_.max_vel_x * params_.sim_time;
  double best_score = std::numeric_limits<double>::max();
  int collisions = 0, unreachable = 0, samples = 0;
  std::vector<Pose2D> trajectory;
  for (int i = 0; i < std::max(1, params_.vx_samples); ++i) {
    const double v =
        params_.vx_samples > 1 ? v_lo + (v_hi - v_lo) * i / (params_.vx_samples - 1) : v_hi;
    for (int j = 0; j <= std::max(1, params_.vth_samples); ++j) {
      // vth_samples + 1 values so that w = 0 (straight ahead) is always among them.
      double w = w_lo + (w_hi - w_lo) * j / std::max(1, params_.vth_samples);
      if (j == params_.vth_samples && w_lo <= 0.0 && w_hi >= 0.0) w = 0.0;
      if (std::abs(v) < params_.min_vel_trans && std::abs(w) < params_.min_vel_theta) continue;
      if (std::abs(v) < params_.min_vel_trans && last_rotation_sign_ != 0 &&
          (w > 0 ? 1 : -1) != last_rotation_sign_) {
        continue;  // would undo the last in-place rotation: oscillation
      }
      ++samples;
      const double obstacle = rollout(costmap, footprint, pose, {v, w}, &trajectory);
      if (obstacle < 0.0 || trajectory.empty()) {
        ++collisions;
        continue;
      }
      // Near the final goal the robot may stop anywhere along the rollout: score the rollout
      // at its point closest to the goal, and drop the forward point (dwa_local_planner also
      // stops pulling the nose within forward_point_distance of the goal).
      std::size_t at = trajectory.size() - 1;
      if (near_goal) {
        double best_gd = std::numeric_limits<double>::max();
        for (std::size_t k = 0; k < trajectory.size(); ++k) {
          const double d = distance(trajectory[k], plan_.back());
          if (d < best_gd) best_gd = d, at = k;
        }
      }
      const Pose2D& end = trajectory[at];
      const double pd = gridDistance(costmap, path_dist_, end.x, end.y);
      const double gd = gridDistance(costmap, goal_dist_, end.x, end.y);
      if (pd < 0.0 || gd < 0.0) {
        ++unreachable;
        continue;
      }
      double pf = pd, gf = gd;
      if (!close_to_goal) {
        const Pose2D front{end.x + params_.forward_point_distance * std::cos(end.yaw),
                           end.y + params_.forward_point_distance * std::sin(end.yaw), end.yaw};
        pf = gridDistance(costmap, path_dist_, front.x, front.y);
        gf = gridDistance(costmap, goal_dist_, front.x, front.y);
        if (pf < 0.0) pf = pd + params_.forward_point_distance;
        if (gf < 0.0) gf = gd + params_.forward_point_distance;
      }
      // Distances in metres: dwa_local_planner's bias * resolution * cells, halved for the
      // end point and the forward point each.
      const double score = params_.path_distance_bias * 0.5 * (pd + pf) +
                           params_.goal_distance_bias * 0.5 * (gd + gf) +
                           params_.occdist_scale * obstacle;
      if (score < best_score) {
        best_score = score;
        result.valid = true;
        result.cmd = {v, w};
        result.score = score;
        result.trajectory = trajectory;
      }
    }
  }
  if (!result.valid) {
    result.reason = "no valid trajectory among " + std::to_string(samples) + " samples (" +
                    std::to_string(collisions) + " collide, " + std::to_string(unreachable) +
                    " end where the path or goal cannot be reached)";
    return result;
  }
  if (std::abs(result.cmd.v) < params_.min_vel_trans && last_rotation_sign_ == 0) {
    last_rotation_sign_ = result.cmd.w > 0 ? 1 : -1;
    rotation_anchor_ = pose;
  }
  return result;
}

}  // namespace shoring_nav
