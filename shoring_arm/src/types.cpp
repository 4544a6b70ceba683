#include "shoring_arm/types.h"

#include <cmath>

namespace shoring_arm {

const char* failureName(Failure failure) {
  switch (failure) {
    case Failure::kNone:
      return "none";
    case Failure::kInvalidInput:
      return "invalid_input";
    case Failure::kNoIkSolution:
      return "no_ik_solution";
    case Failure::kStartInCollision:
      return "start_in_collision";
    case Failure::kGoalInCollision:
      return "goal_in_collision";
    case Failure::kApproachBlocked:
      return "approach_blocked";
    case Failure::kRetreatBlocked:
      return "retreat_blocked";
    case Failure::kPlanningTimedOut:
      return "planning_timed_out";
    case Failure::kTfLookupFailed:
      return "tf_lookup_failed";
    case Failure::kNoJointStates:
      return "no_joint_states";
    case Failure::kControllerUnavailable:
      return "controller_unavailable";
    case Failure::kGripperUnavailable:
      return "gripper_unavailable";
    case Failure::kGraspFailed:
      return "grasp_failed";
    case Failure::kExecutionFailed:
      return "execution_failed";
    case Failure::kPreempted:
      return "preempted";
  }
  return "unknown";
}

double jointDistance(const JointValues& a, const JointValues& b) {
  double sum = 0.0;
  for (int i = 0; i < kArmDof; ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(sum);
}

}  // namespace shoring_arm
