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

// Why a plan failed. Each pick/place failure the issue asks for has a name of its own.
enum class Failure {
  kNone,
  kInvalidInput,      // malformed request (size, limits, planner name, ...)
  kNoIkSolution,      // a required tool pose has no inverse kinematics solution within limits
  kStartInCollision,  // the start configuration collides
  kGoalInCollision,   // every IK solution of the goal pose collides
  kApproachBlocked,   // the straight-line approach (or descent) collides or is not continuous
  kRetreatBlocked,    // the straight-line lift / retreat collides or is not continuous
  kPlanningTimedOut,  // OMPL found no path within the time limit
};

// Stable snake_case name used in action results and the CLI's JSON ("no_ik_solution", ...).
const char* failureName(Failure failure);

double jointDistance(const JointValues& a, const JointValues& b);

}  // namespace shoring_arm
