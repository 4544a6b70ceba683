// Follows joint trajectories on a DriveChain: interpolates set-points between the points
// (cubic Hermite where velocities are given, linear otherwise), streams one per SYNC, checks
// path and goal tolerances and the goal time tolerance, and aborts on a chain fault. The
// semantics and error codes are control_msgs/FollowJointTrajectory's.
#pragma once

#include <chrono>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "shoring_can_driver/drive_chain.h"

namespace shoring_can_driver {

struct TrajectoryPoint {
  std::vector<double> positions;   // rad
  std::vector<double> velocities;  // rad/s; empty: linear interpolation
  double time_from_start_s = 0.0;
};

struct TrajectoryGoal {
  std::vector<std::string> joint_names;
  std::vector<TrajectoryPoint> points;
  // Per joint: > 0 tolerance, 0 default, < 0 no check (control_msgs/JointTolerance).
  std::map<std::string, double> path_tolerance_rad;
  std::map<std::string, double> goal_tolerance_rad;
  double goal_time_tolerance_s = 0.0;                  // 0: default
  std::chrono::steady_clock::time_point start_time{};  // epoch (zero): start at once
};

enum class TrajectoryError {
  kSuccessful = 0,
  kInvalidGoal = -1,
  kInvalidJoints = -2,
  kOldHeaderTimestamp = -3,
  kPathToleranceViolated = -4,
  kGoalToleranceViolated = -5,
};

// A hardware fault (EMCY, a drive that rebooted or left Operational, a lost heartbeat, a
// bus-off) aborts with kPathToleranceViolated, like control_msgs has no code of its own for
// it, and a message that starts with this prefix and names the drive and the cause.
constexpr const char* kHardwareFaultPrefix = "hardware fault: ";

struct TrajectoryDefaults {
  double path_tolerance_rad = -1.0;  // no path check unless the goal asks for one
  double goal_tolerance_rad = 0.01;
  double goal_time_tolerance_s = 0.5;
};

struct TrajectoryStatus {
  enum class Phase { kIdle, kActive, kSucceeded, kAborted, kPreempted } phase = Phase::kIdle;
  TrajectoryError error = TrajectoryError::kSuccessful;
  bool hardware_fault = false;  // aborted by a chain fault (error is kPathToleranceViolated)
  std::string message;
  uint64_t goal_id = 0;
  std::vector<std::string> joint_names;
  std::vector<double> desired, actual, error_rad, desired_velocity;
  double time_s = 0.0;
};

class TrajectoryExecutor {
 public:
  TrajectoryExecutor(DriveChain& chain, TrajectoryDefaults defaults = {});

  // Validates and starts the goal (preempting one that runs); returns its id, or 0 with
  // `error` and `message` set when the goal is rejected.
  uint64_t start(const TrajectoryGoal& goal, TrajectoryError* error, std::string* message);
  // Stops the goal with that id, holding the current position.
  void cancel(uint64_t goal_id);
  TrajectoryStatus status() const;

  // Interpolated positions of a validated goal at time t (s) from its start.
  static void sample(const std::vector<TrajectoryPoint>& points, double t,
                     std::vector<double>* positions, std::vector<double>* velocities);

 private:
  bool onSync(std::chrono::steady_clock::time_point sync_time, std::vector<double>& targets);
  void onFault(const std::string& cause);
  bool validate(const TrajectoryGoal& goal, TrajectoryError* error, std::string* message) const;
  double tolerance(const std::map<std::string, double>& given, const std::string& joint,
                   double fallback) const;

  DriveChain& chain_;
  const TrajectoryDefaults defaults_;
  mutable std::mutex mutex_;
  std::optional<TrajectoryGoal> goal_;
  std::vector<int> joint_index_;         // goal joint -> chain index
  std::vector<TrajectoryPoint> points_;  // with the start point prepended
  std::chrono::steady_clock::time_point started_;
  TrajectoryStatus status_;
  uint64_t next_id_ = 1;
};

}  // namespace shoring_can_driver
