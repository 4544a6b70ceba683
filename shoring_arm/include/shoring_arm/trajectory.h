// Time parameterization of a joint-space path under the joints' velocity and acceleration
// limits. Waypoints whose segments continue in nearly the same direction (the IK steps of a
// straight tool line) form one run; each run follows a trapezoidal (or triangular) profile of
// its joint-space arc length that starts and ends at rest, scaled so that no joint exceeds its
// limits on any segment. Sharp corners (the corners of a sampled path) stop the arm.
#pragma once

#include <vector>

#include "shoring_arm/robot_model.h"

namespace shoring_arm {

struct TrajectoryPoint {
  double time_s = 0.0;
  JointValues positions{};
  JointValues velocities{};
  JointValues accelerations{};
};

// Samples the timed path every sample_period_s (plus every waypoint). Throws InputError for a
// non-positive sample period or limits. A single waypoint gives one point at t = 0.
std::vector<TrajectoryPoint> timeParameterize(const std::vector<JointValues>& path,
                                              const std::array<JointLimit, kArmDof>& limits,
                                              double sample_period_s = 0.05);

// Duration of one rest-to-rest straight motion a -> b.
double segmentDuration(const JointValues& a, const JointValues& b,
                       const std::array<JointLimit, kArmDof>& limits);

}  // namespace shoring_arm
