// Basic types of the arm planner: joint vectors, boxes, named failures.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <stdexcept>
#include <string>

namespace shoring_arm {

constexpr int kArmDof = 6;

// Positions of the six arm joints arm_1_joint ... arm_6_joint, radians.
using JointValues = std::array<double, kArmDof>;

// Bad input that the library cannot work with (a malformed URDF, a box with a negative size, an
// unknown planner name, ...). The message names the problem.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A box in the robot's base frame: the centre's pose and the edge lengths in metres.
struct Box {
  std::string id;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
};

// Why a request failed: planning failures (the library's own), then the failures of a request
// as a whole (locating the block, the start configuration, executing the plan), which the node
// reports with the same type. Every value has a stable name (failureName()).
enum class Failure {
  kNone,
  kInvalidInput,      // malformed request (size, limits, planner name, ...)
  kNoIkSolution,      // a required tool pose has no inverse kinematics solution within limits
  kStartInCollision,  // the start configuration collides
  kGoalInCollision,   // every IK solution of the goal pose collides
  kApproachBlocked,   // the straight-line approach (or descent) collides or is not continuous
  kRetreatBlocked,    // the straight-line lift / retreat collides or is not continuous
  kPlanningTimedOut,  // OMPL found no path within the time limit
  // -- a request as a whole (the arm_planner node) -------------------------------------
  kTfLookupFailed,         // the block, a box or a cloud has no transform to the planning frame
  kNoJointStates,          // no start given and no joint_states with the six arm joints in time
  kControllerUnavailable,  // the FollowJointTrajectory action server does not answer
  kGripperUnavailable,     // a gripper service does not exist (the message names it)
  kGraspFailed,            // the gripper's grasp reported no part (the arm stays where it is)
  kExecutionFailed,        // the controller or the gripper reported an error while executing
  kPreempted,              // the caller cancelled the goal
};

// A failure and what caused it, as it travels from the library to an action result.
struct Status {
  Failure failure = Failure::kNone;
  std::string message;
  bool ok() const { return failure == Failure::kNone; }
  static Status success() { return {}; }
};

// Stable snake_case name used in action results and the CLI's JSON ("no_ik_solution", ...).
const char* failureName(Failure failure);

double jointDistance(const JointValues& a, const JointValues& b);

}  // namespace shoring_arm
