// Dynamic-window local planner for a differential drive (dwa_local_planner's scheme): samples
// (v, w) within the velocity window reachable under the acceleration limits, rolls each out
// for sim_time, drops trajectories whose footprint touches a lethal or inscribed cell or whose
// end cannot reach the path or goal around obstacles, and scores the rest by
//   path_distance_bias * path distance + goal_distance_bias * goal distance
//   + occdist_scale * max obstacle cost
// (distances in metres, measured through free space on the local costmap, at the end point and
// at a point forward_point_distance ahead of it). In-place rotation that would undo the last
// one is suppressed until the robot moved or turned enough (oscillation suppression).
//
// The last stretch to the goal (final_approach_distance > 0): a pose controller in polar
// coordinates (Siegwart's rho, alpha, beta) drives straight to the goal position and heading,
// forwards or, when the goal lies behind, backwards, as long as its rollout is free; the
// rollout scoring alone circles around a goal it cannot hit within a few centimetres.
// latch_xy_goal_tolerance: once the position is reached, only the heading is corrected
// (the position counts as reached while it stays within 3 x xy_goal_tolerance).
#pragma once

#include <string>
#include <vector>

#include "shoring_nav/costmap.h"
#include "shoring_nav/geometry.h"

namespace shoring_nav {

struct LocalPlannerParams {
  double max_vel_x = 0.5;  // m/s
  double min_vel_x = 0.0;
  double max_vel_theta = 1.0;      // rad/s
  double min_vel_trans = 0.1;      // m/s: below this and min_vel_theta a sample counts as standing
  double min_vel_theta = 0.4;      // rad/s
  double acc_lim_x = 2.5;          // m/s^2
  double acc_lim_theta = 3.2;      // rad/s^2
  double sim_time = 1.7;           // s
  double sim_granularity = 0.025;  // m between footprint checks
  double angular_sim_granularity = 0.1;  // rad between footprint checks
  double sim_period = 0.05;              // s: one controller cycle (1 / controller_frequency)
  int vx_samples = 6;
  int vth_samples = 20;
  double path_distance_bias = 32.0;
  double goal_distance_bias = 24.0;
  double occdist_scale = 0.01;
  double forward_point_distance = 0.325;  // m
  double xy_goal_tolerance = 0.1;         // m
  double yaw_goal_tolerance = 0.1;        // rad
  double oscillation_reset_dist = 0.05;   // m
  // rad; dwa_local_planner uses 0.2, but here only in-place rotation reversals are suppressed,
  // so the reset needs a larger turn to keep a rotation going.
  double oscillation_reset_angle = 0.8;
  // m; 0: off. Within this distance of the goal the pose controller drives (see above).
  double final_approach_distance = 0.0;
  double final_approach_max_vel = 0.25;  // m/s, forwards or backwards
  // s; 0: none. How late the base may carry out a command (the command topic, a simulator
  // running faster than real time): the turn on the spot to the goal's heading brakes this
  // much earlier, and ends no faster than a base that stops this late can stop within
  // yaw_goal_tolerance (below min_vel_theta if need be). A tolerance of 0.03 rad at the
  // min_vel_theta of 0.4 rad/s was overshot with 0.1 s of latency, back and forth.
  double command_latency_s = 0.0;
  bool latch_xy_goal_tolerance = false;
};

struct LocalPlanResult {
  bool valid = false;
  Twist2D cmd;
  std::string reason;  // why no command was found
  double score = 0.0;
  std::vector<Pose2D> trajectory;  // the chosen rollout
};

// Footprint cost as base_local_planner's CostmapModel: -1 if the footprint touches a lethal
// cell (or its centre an inscribed one), -2 if it leaves the map, else the highest cell cost.
double footprintCost(const Costmap2D& costmap, const Polygon& footprint, const Pose2D& pose);
// The footprint's outline only, as base_local_planner's CostmapModel checks a polygon: -1 if
// an edge touches a lethal cell, -2 if it leaves the map, else the highest cost on the edges.
// A centre within the inscribed radius of an obstacle is no collision for a rectangular
// footprint whose sides reach no farther than that radius: the recoveries move a base out of
// such a spot, where footprintCost rejects every pose.
double footprintEdgeCost(const Costmap2D& costmap, const Polygon& footprint, const Pose2D& pose);

class LocalPlanner {
 public:
  explicit LocalPlanner(const LocalPlannerParams& params = {});
  const LocalPlannerParams& params() const { return params_; }

  // The global plan, in the local costmap's frame. keep_state: the same plan moved into a
  // new frame (keeps the oscillation suppression going).
  void setPlan(const std::vector<Pose2D>& plan, bool keep_state = false);
  const std::vector<Pose2D>& plan() const { return plan_; }
  bool isGoalReached(const Pose2D& pose) const;
  bool isPositionReached(const Pose2D& pose) const;

  // One controller cycle: the velocity command for the robot at pose moving with velocity.
  LocalPlanResult computeVelocity(const Costmap2D& costmap, const Polygon& footprint,
                                  const Pose2D& pose, const Twist2D& velocity);

 private:
  LocalPlanResult approachGoal(const Costmap2D& costmap, const Polygon& footprint,
                               const Pose2D& pose, const Twist2D& velocity);
  Twist2D approachCommand(const Pose2D& pose, const Twist2D& velocity, int direction) const;
  void resetGoalState();
  LocalPlanResult rotateToGoal(const Costmap2D& costmap, const Polygon& footprint,
                               const Pose2D& pose, const Twist2D& velocity);
  void computeDistanceGrids(const Costmap2D& costmap, const Pose2D& pose);
  double rollout(const Costmap2D& costmap, const Polygon& footprint, const Pose2D& pose,
                 const Twist2D& sample, std::vector<Pose2D>* trajectory) const;
  double gridDistance(const Costmap2D& costmap, const std::vector<float>& grid, double x,
                      double y) const;

  LocalPlannerParams params_;
  std::vector<Pose2D> plan_;
  std::vector<float> path_dist_;  // metres through free cells, < 0 unreachable
  std::vector<float> goal_dist_;
  // Oscillation suppression.
  int last_rotation_sign_ = 0;
  Pose2D rotation_anchor_;
  // Per goal (kept while new plans end at the same goal): the latched position, and the
  // direction the final approach drives in (+1 forwards, -1 backwards, 0 not chosen yet).
  Pose2D goal_;
  bool position_latched_ = false;
  int approach_direction_ = 0;
};

}  // namespace shoring_nav
