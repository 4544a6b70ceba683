// move_base's control loop without ROS: a state machine (PLANNING, CONTROLLING, CLEARING)
// that plans on the global costmap, follows the plan with the local planner and, when stuck,
// runs the recovery behaviours in move_base's order: conservative costmap reset, rotation in
// place, aggressive reset, rotation, abort; with backout_distance_m a straight back-out before
// each rotation. The transitions are a table (kNavTransitions).
// Not thread-safe: the caller serialises step(), setGoal() and the costmap updates.
#pragma once

#include <string>
#include <vector>

#include "shoring_nav/costmap.h"
#include "shoring_nav/global_planner.h"
#include "shoring_nav/local_planner.h"

namespace shoring_nav {

enum class NavState { kIdle, kPlanning, kControlling, kClearing };

enum class NavEvent {
  kGoalReceived,
  kPlanFound,
  kPlanningFailed,  // no plan within planner_patience / max_planning_retries
  kGoalReached,
  kOscillation,      // not moved oscillation_distance within oscillation_timeout
  kControlFailed,    // no valid command, still within controller_patience: replan
  kControlTimedOut,  // no valid command for controller_patience
  kRecoveryDone,
  kRecoveriesExhausted,
  kCancelled,
};

struct NavTransition {
  int number;  // label used in logs and docs
  NavState from;
  NavEvent event;
  NavState to;
};

// move_base's transitions (move_base.cpp executeCycle), numbered.
constexpr NavTransition kNavTransitions[] = {
    {1, NavState::kIdle, NavEvent::kGoalReceived, NavState::kPlanning},
    {2, NavState::kPlanning, NavEvent::kPlanFound, NavState::kControlling},
    {3, NavState::kPlanning, NavEvent::kPlanningFailed, NavState::kClearing},
    {4, NavState::kControlling, NavEvent::kGoalReached, NavState::kIdle},
    {5, NavState::kControlling, NavEvent::kOscillation, NavState::kClearing},
    {6, NavState::kControlling, NavEvent::kControlFailed, NavState::kPlanning},
    {7, NavState::kControlling, NavEvent::kControlTimedOut, NavState::kClearing},
    {8, NavState::kClearing, NavEvent::kRecoveryDone, NavState::kPlanning},
    {9, NavState::kClearing, NavEvent::kRecoveriesExhausted, NavState::kIdle},
    {10, NavState::kPlanning, NavEvent::kGoalReceived, NavState::kPlanning},
    {11, NavState::kControlling, NavEvent::kGoalReceived, NavState::kPlanning},
    {12, NavState::kClearing, NavEvent::kGoalReceived, NavState::kPlanning},
    {13, NavState::kPlanning, NavEvent::kCancelled, NavState::kIdle},
    {14, NavState::kControlling, NavEvent::kCancelled, NavState::kIdle},
    {15, NavState::kClearing, NavEvent::kCancelled, NavState::kIdle},
    // Not move_base's (it keeps following the old plan): a replan while driving finds the goal
    // inside an obstacle; the old plan leads into that obstacle.
    {16, NavState::kControlling, NavEvent::kPlanningFailed, NavState::kClearing},
};

enum class RecoveryBehavior { kConservativeReset, kBackOut, kRotate, kAggressiveReset };

// move_base's default recovery_behaviors, in order, with a back-out before each rotation
// (skipped while backout_distance_m is 0, as the rotations are without
// clearing_rotation_allowed); after the last one the goal is aborted.
constexpr RecoveryBehavior kRecoverySequence[] = {
    RecoveryBehavior::kConservativeReset, RecoveryBehavior::kBackOut, RecoveryBehavior::kRotate,
    RecoveryBehavior::kAggressiveReset,   RecoveryBehavior::kBackOut, RecoveryBehavior::kRotate};

const char* navStateName(NavState state);
const char* recoveryName(RecoveryBehavior behavior);

// planner.makePlan, and when the start lies in an obstacle's inflated margin (a coarse costmap
// can put a base that stands clear there), the plan from the nearest cell outside it, at most
// 0.3 m away, with the start prepended (global_planner clears the robot's own cell likewise).
PlanResult planFromFreeStart(GlobalPlanner& planner, const Costmap2D& costmap, const Pose2D& start,
                             const Pose2D& goal, double tolerance_m = -1.0);

struct NavigatorParams {
  double planner_frequency = 0.0;     // Hz; 0: plan once per goal and when control fails
  double planner_patience = 5.0;      // s
  int max_planning_retries = -1;      // -1: unlimited within planner_patience
  double controller_patience = 15.0;  // s
  double oscillation_timeout = 0.0;   // s; 0 disables
  double oscillation_distance = 0.5;  // m
  bool recovery_behavior_enabled = true;
  bool clearing_rotation_allowed = true;
  double conservative_reset_dist = 3.0;  // m
  double aggressive_reset_dist = -1.0;   // m; < 0: 4 * circumscribed radius, as move_base
  double rotate_speed = 1.0;             // rad/s of the rotate recovery
  // m; 0: off. The back-out recovery: a base wedged beside an obstacle, with no room to turn
  // or to follow its plan, drives straight backwards (the reverse of the way it came in) up
  // to this far at backout_speed_mps, while the footprint stays clear of lethal cells of the
  // local costmap backout_check_distance_m ahead of it; when the way back is blocked from the
  // start, forwards instead. The replanned path then starts where the base can turn.
  double backout_distance_m = 0.0;
  double backout_speed_mps = 0.1;         // m/s
  double backout_check_distance_m = 0.1;  // m
  // Every recovery ends within this time (s), done or not (a rotation blocked by a wall, or
  // one the base does not carry out): the next one follows, after the last the goal aborts.
  double recovery_time_limit_s = 30.0;
  double controller_period = 0.05;  // s
  // A goal counts as reached only once the base stands (|v| and |w| below these, m/s and
  // rad/s; both 0: at once, as move_base): an arm planned from the pose of a base still turning
  // misses its target by what the base turns after. Until then the command is zero.
  double goal_stop_vel = 0.0;
  double goal_stop_vel_theta = 0.0;
  // m; 0: off. The global plan ends with a straight run of this length along the goal's
  // heading (when that run is free): the base arrives facing the way it must stand, and
  // needs no turn on the spot beside the tower or the heap.
  double goal_approach_distance = 0.0;
};

enum class NavStatus { kIdle, kActive, kSucceeded, kAborted };

struct NavOutput {
  Twist2D cmd;
  NavStatus status = NavStatus::kIdle;
  std::string message;  // why it aborted, or what happened this cycle
  bool new_plan = false;
};

class Navigator {
 public:
  Navigator(const NavigatorParams& params, LayeredCostmap& global_costmap,
            LayeredCostmap& local_costmap, GlobalPlanner& planner, LocalPlanner& controller);

  void setGoal(const Pose2D& goal, double now_s);
  void cancel();
  // One control cycle at time now_s for the robot at pose (the global costmap's frame) with
  // velocity. local_from_global: the global frame's pose in the local costmap's frame (odom in
  // move_base's usual setup; identity when both costmaps share a frame): the local costmap, the
  // controller and its copy of the plan work in that frame.
  NavOutput step(double now_s, const Pose2D& pose, const Twist2D& velocity,
                 const Pose2D& local_from_global = {});

  NavState state() const { return state_; }
  const std::vector<Pose2D>& plan() const { return plan_; }
  const Pose2D& goal() const { return goal_; }
  // Transition numbers taken so far (for tests and diagnostics).
  const std::vector<int>& history() const { return history_; }
  const std::vector<RecoveryBehavior>& recoveriesRun() const { return recoveries_run_; }

 private:
  void fire(NavEvent event);
  bool planNow(const Pose2D& pose, std::string& reason, PlanStatus* status = nullptr);
  NavOutput runRecovery(double now_s, const Pose2D& pose, const Pose2D& local_pose);
  // One cycle of the back-out recovery; true once it is done (far enough, blocked, no way).
  bool backOut(const Pose2D& local_pose, NavOutput& out);
  bool straightRunFree(const Pose2D& local_pose, int direction) const;
  bool standsStill(const Twist2D& velocity) const;
  PlanResult planWithApproach(const Pose2D& pose);
  PlanResult planFromFreeStart(const Pose2D& pose, const Pose2D& goal);
  void passVia(const Pose2D& pose);
  void sendPlanToController(const Pose2D& local_from_global, bool new_plan);

  NavigatorParams params_;
  LayeredCostmap& global_;
  LayeredCostmap& local_;
  GlobalPlanner& planner_;
  LocalPlanner& controller_;
  NavState state_ = NavState::kIdle;
  Pose2D goal_;
  std::vector<Pose2D> plan_;
  Pose2D plan_frame_;  // local_from_global of the controller's copy of the plan
  // goal_approach_distance: plan_[via_index_] is the start of the straight run; until the base
  // passes it (via_done_), the controller gets the plan only up to there.
  long via_index_ = -1;
  bool via_done_ = false;
  std::vector<int> history_;
  std::vector<RecoveryBehavior> recoveries_run_;
  double last_valid_plan_s_ = 0.0;
  double last_plan_attempt_s_ = -1e9;
  double last_valid_control_s_ = 0.0;
  int planning_retries_ = 0;
  Pose2D oscillation_pose_;
  double last_oscillation_reset_s_ = 0.0;
  std::size_t recovery_index_ = 0;
  bool rotating_ = false;      // the current rotate or back-out recovery has started
  Pose2D backout_start_;       // in the local costmap's frame
  int backout_direction_ = 0;  // -1 backwards, +1 forwards, 0 not chosen yet
  double rotated_rad_ = 0.0;
  double recovery_started_s_ = 0.0;
  double last_yaw_ = 0.0;
  std::string last_failure_;
};

}  // namespace shoring_nav
