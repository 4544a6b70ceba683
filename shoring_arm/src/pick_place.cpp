#include "shoring_arm/pick_place.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "shoring_arm/log.h"

namespace shoring_arm {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr size_t kMaxCandidates = 4;  // good pre-grasp configurations handed to the planner

std::string describe(const Eigen::Vector3d& p) {
  std::ostringstream out;
  out.precision(3);
  out << std::fixed << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return out.str();
}

double largestStep(const JointValues& a, const JointValues& b) {
  double step = 0.0;
  for (int i = 0; i < kArmDof; ++i) step = std::max(step, std::abs(a[i] - b[i]));
  return step;
}

Eigen::Isometry3d raised(const Eigen::Isometry3d& pose, double dz_m) {
  Eigen::Isometry3d out = pose;
  out.translation().z() += dz_m;
  return out;
}

}  // namespace

const char* gripperCommandName(GripperCommand command) {
  switch (command) {
    case GripperCommand::kNone:
      return "none";
    case GripperCommand::kOpen:
      return "open";
    case GripperCommand::kGrasp:
      return "grasp";
  }
  return "unknown";
}

size_t PickPlaceResult::waypointCount() const {
  size_t count = 0;
  for (const auto& segment : segments) count += segment.path.size();
  return count;
}

double PickPlaceResult::durationS() const {
  double total = 0.0;
  for (const auto& segment : segments) {
    if (!segment.trajectory.empty()) total += segment.trajectory.back().time_s;
  }
  return total;
}

PickPlacePlanner::PickPlacePlanner(std::shared_ptr<const ArmKinematics> kinematics,
                                   PickPlaceOptions options)
    : kinematics_(std::move(kinematics)), options_(std::move(options)) {}

Eigen::Isometry3d PickPlacePlanner::nominalGraspInTool() const {
  // tool = block * T(0, 0, offset) * Rx(pi): the TCP at the block centre, z down.
  Eigen::Isometry3d block_to_tool = Eigen::Isometry3d::Identity();
  block_to_tool.translation().z() = options_.grasp_height_offset_m;
  block_to_tool.rotate(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()));
  return block_to_tool.inverse();
}

std::vector<Eigen::Isometry3d> PickPlacePlanner::graspPoses(const Eigen::Isometry3d& block) const {
  // Only the block's yaw counts (it lies flat); both wrist turns grasp it the same way.
  const Eigen::Vector3d x_axis = block.linear().col(0);
  const double yaw = std::atan2(x_axis.y(), x_axis.x());
  std::vector<Eigen::Isometry3d> poses;
  for (double turn : {0.0, kPi}) {
    Eigen::Isometry3d flat = Eigen::Isometry3d::Identity();
    flat.translation() = block.translation();
    flat.rotate(Eigen::AngleAxisd(yaw + turn, Eigen::Vector3d::UnitZ()));
    poses.push_back(flat * nominalGraspInTool().inverse());
  }
  return poses;
}

Box PickPlacePlanner::clearedBox(const Box& block) const {
  Box cleared = block;
  cleared.size_m = (block.size_m.array() - 2.0 * options_.block_clearance_m).max(1e-4);
  return cleared;
}

PickPlacePlanner::LinePlan PickPlacePlanner::line(const CollisionWorld& world,
                                                  const JointValues& q_from,
                                                  const Eigen::Isometry3d& from,
                                                  const Eigen::Vector3d& offset_m) const {
  LinePlan plan;
  plan.path.push_back(q_from);
  const int steps =
      std::max(1, static_cast<int>(std::ceil(offset_m.norm() / options_.cartesian_step_m)));
  JointValues q = q_from;
  for (int k = 1; k <= steps; ++k) {
    Eigen::Isometry3d pose = from;
    pose.translation() += offset_m * (static_cast<double>(k) / steps);
    JointValues next;
    if (!kinematics_->nearest(pose, q, next)) return plan;
    if (largestStep(q, next) > options_.max_joint_step_rad) return plan;
    if (!world.isMotionValid(q, next, options_.planner.resolution_rad)) return plan;
    plan.path.push_back(next);
    q = next;
  }
  plan.ok = true;
  return plan;
}

void PickPlacePlanner::finish(PickPlaceResult& result) const {
  for (auto& segment : result.segments) {
    segment.trajectory =
        timeParameterize(segment.path, kinematics_->model().limits(), options_.sample_period_s);
  }
  if (!result.segments.empty()) result.final_configuration = result.segments.back().path.back();
}

PickPlaceResult PickPlacePlanner::run(const CollisionWorld& world, const JointValues& start,
                                      const Box& block, bool pick) const {
  PickPlaceResult result;
  auto fail = [&](Failure failure, const std::string& message) {
    result.failure = failure;
    result.message = message;
    log(LogLevel::kInfo, std::string(pick ? "pick" : "place") + " failed (" + failureName(failure) +
                             "): " + message);
    return result;
  };
  if (!(block.size_m.minCoeff() > 0.0) || !block.size_m.allFinite() ||
      !block.pose.matrix().allFinite()) {
    return fail(Failure::kInvalidInput, "the block needs a finite pose and three positive sizes");
  }
  if (!kinematics_->model().withinLimits(start)) {
    return fail(Failure::kInvalidInput, "the start configuration is outside the joint limits");
  }
  const Box cleared = clearedBox(block);
  const double grip_width_m = std::min(block.size_m.x(), options_.open_width_m);

  // The world before (gripper at `before_width`) and after the grasp or release.
  CollisionWorld before = world;
  CollisionWorld after = world;
  Eigen::Isometry3d block_in_tool = nominalGraspInTool();
  if (pick) {
    before.detach();
    before.setGripperOpening(options_.open_width_m);
    after.detach();
    after.removeObject(block.id);
    Box held = cleared;
    held.pose = block_in_tool;
    after.attachBox(held);
    after.setGripperOpening(grip_width_m);
  } else {
    if (before.hasAttached()) {
      block_in_tool = before.attached().pose;
    } else {
      Box held = cleared;
      held.pose = block_in_tool;
      before.attachBox(held);
      before.setGripperOpening(grip_width_m);
    }
    after.detach();
    Box placed = cleared;
    after.addBox(placed);
    after.setGripperOpening(options_.open_width_m);
  }
  // The world in which the grasp / place configuration itself must be free.
  const CollisionWorld& at_goal = pick ? after : before;

  const std::string contact = before.firstContact(start);
  if (!contact.empty()) {
    return fail(Failure::kStartInCollision, "the start configuration collides: " + contact);
  }

  // Tool poses at the grasp (pick) or at the placed block (place): both wrist turns.
  std::vector<Eigen::Isometry3d> goals;
  for (double turn : {0.0, kPi}) {
    Eigen::Isometry3d flat = block.pose;
    flat.rotate(Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()));
    goals.push_back(flat * block_in_tool.inverse());
  }
  if (pick) goals = graspPoses(block.pose);

  struct Candidate {
    JointValues pre;
    std::vector<JointValues> approach, retreat;
  };
  std::vector<Candidate> good;
  bool any_ik = false, any_goal_free = false, any_approach = false;
  std::string goal_contact;
  const Eigen::Vector3d down(0.0, 0.0, -options_.approach_distance_m);
  const Eigen::Vector3d up(0.0, 0.0, options_.retreat_distance_m);
  for (const auto& goal : goals) {
    const auto at_goal_solutions = kinematics_->inverse(goal, start);
    const Eigen::Isometry3d pre_pose = raised(goal, options_.approach_distance_m);
    const auto pre_solutions = kinematics_->inverse(pre_pose, start);
    if (at_goal_solutions.empty() || pre_solutions.empty()) continue;
    any_ik = true;
    for (const auto& q : at_goal_solutions) {
      if (at_goal.isValid(q)) {
        any_goal_free = true;
      } else if (goal_contact.empty()) {
        goal_contact = at_goal.firstContact(q);
      }
    }
    for (const auto& pre : pre_solutions) {
      if (good.size() >= kMaxCandidates) break;
      if (!before.isValid(pre)) continue;
      LinePlan approach = line(before, pre, pre_pose, down);
      if (!approach.ok) continue;
      // Close (pick) or open (place) at the bottom, then go straight up in the world after.
      any_approach = true;
      LinePlan retreat = line(after, approach.path.back(), goal, up);
      if (!retreat.ok) continue;
      good.push_back({pre, approach.path, retreat.path});
    }
  }
  const std::string where = describe(block.pose.translation());
  if (!any_ik) {
    return fail(Failure::kNoIkSolution,
                "no inverse kinematics solution within the joint limits "
                "for the gripper above or at the block at " +
                    where);
  }
  if (!any_goal_free) {
    return fail(Failure::kGoalInCollision,
                std::string(pick ? "grasping" : "placing") + " the block at " + where +
                    " collides in every arm configuration: " + goal_contact);
  }
  if (good.empty()) {
    if (!any_approach) {
      return fail(Failure::kApproachBlocked, "no collision-free straight-line " +
                                                 std::string(pick ? "approach to" : "descent to") +
                                                 " the block at " + where);
    }
    return fail(Failure::kRetreatBlocked, "no collision-free straight-line " +
                                              std::string(pick ? "lift of" : "retreat from") +
                                              " the block at " + where);
  }

  std::vector<JointValues> pre_configurations;
  for (const auto& candidate : good) pre_configurations.push_back(candidate.pre);
  MotionPlan transfer = planMotion(before, start, pre_configurations, options_.planner);
  if (!transfer.success) return fail(transfer.failure, transfer.message);
  const Candidate* chosen = &good.front();
  for (const auto& candidate : good) {
    if (jointDistance(candidate.pre, transfer.path.back()) <
        jointDistance(chosen->pre, transfer.path.back())) {
      chosen = &candidate;
    }
  }
  const double open = options_.open_width_m, closed = options_.closed_width_m;
  using G = GripperCommand;
  if (pick) {
    result.segments.push_back({"transfer", transfer.path, {}, open, false, G::kOpen, G::kNone});
    result.segments.push_back(
        {"approach", chosen->approach, {}, closed, false, G::kNone, G::kGrasp});
    result.segments.push_back({"lift", chosen->retreat, {}, closed, true, G::kNone, G::kNone});
  } else {
    result.segments.push_back({"transfer", transfer.path, {}, closed, true, G::kNone, G::kNone});
    result.segments.push_back({"descend", chosen->approach, {}, open, true, G::kNone, G::kOpen});
    result.segments.push_back({"retreat", chosen->retreat, {}, open, false, G::kNone, G::kNone});
  }
  finish(result);
  result.success = true;
  return result;
}

PickPlaceResult PickPlacePlanner::planPick(const CollisionWorld& world, const JointValues& start,
                                           const Box& block) const {
  const auto t0 = std::chrono::steady_clock::now();
  PickPlaceResult result = run(world, start, block, true);
  result.planning_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

PickPlaceResult PickPlacePlanner::planPlace(const CollisionWorld& world, const JointValues& start,
                                            const Box& block) const {
  const auto t0 = std::chrono::steady_clock::now();
  PickPlaceResult result = run(world, start, block, false);
  result.planning_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

PickPlaceResult PickPlacePlanner::planMoveTo(const CollisionWorld& world, const JointValues& start,
                                             const JointValues& goal) const {
  PickPlaceResult result;
  if (!kinematics_->model().withinLimits(goal)) {
    result.failure = Failure::kInvalidInput;
    result.message = "the goal configuration is outside the joint limits";
    return result;
  }
  MotionPlan plan = planMotion(world, start, {goal}, options_.planner);
  result.planning_time_s = plan.planning_time_s;
  if (!plan.success) {
    result.failure = plan.failure;
    result.message = plan.message;
    return result;
  }
  const double width = world.gripperOpening();
  result.segments.push_back({"transfer", plan.path, {}, width, world.hasAttached()});
  finish(result);
  result.success = true;
  return result;
}

}  // namespace shoring_arm
