#include "shoring_arm/motion_planner.h"

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>

#include "shoring_arm/log.h"

namespace shoring_arm {
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

class WorldValidityChecker : public ob::StateValidityChecker {
 public:
  WorldValidityChecker(const ob::SpaceInformationPtr& si, const CollisionWorld& world)
      : ob::StateValidityChecker(si), world_(world) {}
  bool isValid(const ob::State* state) const override {
    JointValues q;
    const auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int i = 0; i < kArmDof; ++i) q[i] = values[i];
    return world_.isValid(q);
  }

 private:
  const CollisionWorld& world_;
};

JointValues toJoints(const ob::State* state) {
  const auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
  JointValues q;
  for (int i = 0; i < kArmDof; ++i) q[i] = values[i];
  return q;
}

// Motion validation with the world's own stepping (no joint moves more than resolution_rad
// between two checked states), so that the planner and every later check of a path agree.
class WorldMotionValidator : public ob::MotionValidator {
 public:
  WorldMotionValidator(const ob::SpaceInformationPtr& si, const CollisionWorld& world,
                       double resolution_rad)
      : ob::MotionValidator(si), world_(world), resolution_rad_(resolution_rad) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool valid = world_.isMotionValid(toJoints(s1), toJoints(s2), resolution_rad_);
    valid ? ++valid_ : ++invalid_;
    return valid;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const JointValues a = toJoints(s1), b = toJoints(s2);
    double longest = 0.0;
    for (int i = 0; i < kArmDof; ++i) longest = std::max(longest, std::abs(b[i] - a[i]));
    const int steps = std::max(1, static_cast<int>(std::ceil(longest / resolution_rad_)));
    for (int k = 1; k <= steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      JointValues q;
      for (int i = 0; i < kArmDof; ++i) q[i] = a[i] + t * (b[i] - a[i]);
      if (!world_.isValid(q)) {
        last_valid.second = static_cast<double>(k - 1) / steps;
        if (last_valid.first)
          si_->getStateSpace()->interpolate(s1, s2, last_valid.second, last_valid.first);
        ++invalid_;
        return false;
      }
    }
    ++valid_;
    return true;
  }

 private:
  const CollisionWorld& world_;
  double resolution_rad_;
};

// The one table of OMPL planners: name -> factory.
using PlannerFactory = ob::PlannerPtr (*)(const ob::SpaceInformationPtr&);
template <typename Planner>
ob::PlannerPtr make(const ob::SpaceInformationPtr& si) {
  return std::make_shared<Planner>(si);
}
struct PlannerEntry {
  const char* name;
  PlannerFactory factory;
};
constexpr PlannerEntry kPlanners[] = {
    {"RRTConnect", make<og::RRTConnect>},
    {"RRT", make<og::RRT>},
    {"BiTRRT", make<og::BiTRRT>},
    {"PRM", make<og::PRM>},
    {"LazyPRM", make<og::LazyPRM>},
    {"KPIECE1", make<og::KPIECE1>},
    {"BKPIECE1", make<og::BKPIECE1>},
    {"LBKPIECE1", make<og::LBKPIECE1>},
    {"EST", make<og::EST>},
    {"BiEST", make<og::BiEST>},
    {"SBL", make<og::SBL>},
};

const PlannerEntry* findPlanner(const std::string& name) {
  for (const auto& entry : kPlanners) {
    if (name == entry.name) return &entry;
  }
  return nullptr;
}

void quietOmpl() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); });
}

}  // namespace

const std::vector<std::string>& plannerNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& entry : kPlanners) out.emplace_back(entry.name);
    return out;
  }();
  return names;
}

Status checkPlannerName(const std::string& name) {
  if (findPlanner(name)) return Status::success();
  std::string known;
  for (const auto& entry : kPlanners)
    known += (known.empty() ? "" : ", ") + std::string(entry.name);
  return {Failure::kInvalidInput, "unknown OMPL planner '" + name + "' (one of " + known + ")"};
}

MotionPlan planMotion(const CollisionWorld& world, const JointValues& start,
                      const std::vector<JointValues>& goals, const PlannerOptions& options) {
  quietOmpl();
  const auto t0 = std::chrono::steady_clock::now();
  auto finish = [&](MotionPlan plan) {
    plan.planning_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return plan;
  };
  MotionPlan plan;
  if (!(options.timeout_s > 0.0) || !(options.resolution_rad > 0.0)) {
    plan.failure = Failure::kInvalidInput;
    plan.message = "planning timeout and motion resolution must be > 0";
    return finish(plan);
  }
  const PlannerEntry* planner_entry = findPlanner(options.planner);
  if (!planner_entry) {
    const Status status = checkPlannerName(options.planner);
    plan.failure = status.failure;
    plan.message = status.message;
    return finish(plan);
  }
  const RobotModel& model = world.model();
  if (!model.withinLimits(start)) {
    plan.failure = Failure::kInvalidInput;
    plan.message = "the start configuration is outside the joint limits";
    return finish(plan);
  }
  const std::string contact = world.firstContact(start);
  if (!contact.empty()) {
    plan.failure = Failure::kStartInCollision;
    plan.message = "the start configuration collides: " + contact;
    return finish(plan);
  }
  std::vector<JointValues> valid_goals;
  for (const auto& goal : goals) {
    if (world.isValid(goal)) valid_goals.push_back(goal);
  }
  if (valid_goals.empty()) {
    plan.failure = Failure::kGoalInCollision;
    plan.message = goals.empty() ? "no goal configuration given"
                                 : "every goal configuration collides (first: " +
                                       world.firstContact(goals.front()) + ")";
    return finish(plan);
  }
  // Direct motion first: a straight joint-space segment needs no sampling.
  for (const auto& goal : valid_goals) {
    if (options.try_direct && world.isMotionValid(start, goal, options.resolution_rad)) {
      plan.success = true;
      plan.path = {start, goal};
      return finish(plan);
    }
  }

  auto space = std::make_shared<ob::RealVectorStateSpace>(kArmDof);
  ob::RealVectorBounds bounds(kArmDof);
  for (int i = 0; i < kArmDof; ++i) {
    bounds.setLow(i, model.limits()[i].lower_rad);
    bounds.setHigh(i, model.limits()[i].upper_rad);
  }
  space->setBounds(bounds);
  og::SimpleSetup setup(space);
  const ob::SpaceInformationPtr& si = setup.getSpaceInformation();
  setup.setStateValidityChecker(std::make_shared<WorldValidityChecker>(si, world));
  si->setStateValidityCheckingResolution(options.resolution_rad / space->getMaximumExtent());
  si->setMotionValidator(std::make_shared<WorldMotionValidator>(si, world, options.resolution_rad));
  ob::ScopedState<> start_state(space);
  for (int i = 0; i < kArmDof; ++i) start_state[i] = start[i];
  setup.setStartState(start_state);
  auto goal_states = std::make_shared<ob::GoalStates>(si);
  for (const auto& goal : valid_goals) {
    ob::ScopedState<> state(space);
    for (int i = 0; i < kArmDof; ++i) state[i] = goal[i];
    goal_states->addState(state);
  }
  setup.setGoal(goal_states);
  setup.setPlanner(planner_entry->factory(si));
  setup.setup();
  const ob::PlannerStatus status = setup.solve(options.timeout_s);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    plan.failure = Failure::kPlanningTimedOut;
    plan.message = options.planner + " found no path within " + std::to_string(options.timeout_s) +
                   " s (" + status.asString() + ")";
    return finish(plan);
  }
  og::PathGeometric& path = setup.getSolutionPath();
  if (options.simplify) {
    og::PathSimplifier simplifier(si);
    const auto deadline = ob::timedPlannerTerminationCondition(options.simplify_timeout_s);
    simplifier.simplify(path, deadline);
  }
  for (size_t k = 0; k < path.getStateCount(); ++k) {
    plan.path.push_back(toJoints(path.getState(k)));
  }
  plan.path.front() = start;
  plan.success = true;
  log(LogLevel::kDebug,
      options.planner + ": path with " + std::to_string(plan.path.size()) + " waypoints");
  return finish(plan);
}

}  // namespace shoring_arm
