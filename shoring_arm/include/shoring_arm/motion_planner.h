// Joint-space motion planning with OMPL: one thread-safe validity checker (CollisionWorld::
// isValid), discrete motion validation at a configurable resolution, RRTConnect by default or
// any planner named in plannerNames(), path simplification.
#pragma once

#include <string>
#include <vector>

#include "shoring_arm/collision_world.h"

namespace shoring_arm {

struct PlannerOptions {
  std::string planner = "RRTConnect";
  double timeout_s = 1.0;
  double resolution_rad = 0.02;  // largest joint step between two checked states of a motion
  bool try_direct = true;        // first try the straight joint-space motion to each goal
  bool simplify = true;
  double simplify_timeout_s = 0.05;
};

struct MotionPlan {
  bool success = false;
  Failure failure = Failure::kNone;
  std::string message;
  std::vector<JointValues> path;  // start ... goal
  double planning_time_s = 0.0;
};

// Names accepted in PlannerOptions::planner (the one table of OMPL planners).
const std::vector<std::string>& plannerNames();
// kInvalidInput naming the known planners when `name` is not one of them.
Status checkPlannerName(const std::string& name);

// Plans from `start` to any of `goals` (already checked collision-free or not: the planner
// drops invalid ones and reports kGoalInCollision if none is left). Throws nothing; bad options
// give kInvalidInput.
MotionPlan planMotion(const CollisionWorld& world, const JointValues& start,
                      const std::vector<JointValues>& goals, const PlannerOptions& options);

}  // namespace shoring_arm
