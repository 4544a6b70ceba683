#include "shoring_arm/arm_planner.h"

#include <cmath>
#include <sstream>

#include "shoring_arm/log.h"

namespace shoring_arm {
namespace {

void requireFinite(double value, const std::string& name) {
  if (!std::isfinite(value)) throw InputError(name + " is not a finite number");
}

void requirePositive(double value, const std::string& name) {
  requireFinite(value, name);
  if (!(value > 0.0)) throw InputError(name + " must be > 0, got " + std::to_string(value));
}

void requireNonNegative(double value, const std::string& name) {
  requireFinite(value, name);
  if (value < 0.0) throw InputError(name + " must be >= 0, got " + std::to_string(value));
}

PickPlaceResult failed(Failure failure, const std::string& message) {
  PickPlaceResult result;
  result.failure = failure;
  result.message = message;
  return result;
}

}  // namespace

void ArmPlannerConfig::validate(const RobotModel& model) const {
  const PlannerOptions& planner = pick_place.planner;
  if (const Status status = checkPlannerName(planner.planner); !status.ok()) {
    throw InputError("planner: " + status.message);
  }
  requirePositive(planner.timeout_s, "planning_timeout_s");
  requirePositive(planner.resolution_rad, "motion_resolution_rad");
  requireNonNegative(pick_place.approach_distance_m, "approach_distance_m");
  requireNonNegative(pick_place.retreat_distance_m, "retreat_distance_m");
  requirePositive(pick_place.open_width_m, "gripper_open_m");
  requirePositive(pick_place.closed_width_m, "gripper_closed_m");
  if (!(pick_place.closed_width_m < pick_place.open_width_m)) {
    throw InputError("gripper_closed_m must be below gripper_open_m");
  }
  requireFinite(pick_place.grasp_height_offset_m, "grasp_height_offset_m");
  for (int i = 0; i < 3; ++i) requirePositive(default_block_size_m[i], "block_size_m");
  requirePositive(octree_resolution_m, "octree_resolution_m");
  requireNonNegative(same_block_m, "same_block_m");
  for (const auto& [name, q] : named_configurations) {
    checkNamedConfiguration("named_configurations/" + name, std::vector<double>(q.begin(), q.end()),
                            model);
  }
}

ArmPlanner::ArmPlanner(Arm arm, ArmPlannerConfig config)
    : arm_(std::move(arm)),
      config_(std::move(config)),
      planner_(arm_.kinematics, config_.pick_place) {
  config_.validate(*arm_.model);
}

CollisionWorld ArmPlanner::world(const WorldState& state, bool with_held) const {
  SceneDescription scene;
  scene.blocks = state.blocks;
  scene.obstacles = state.obstacles;
  scene.points_m = state.cloud_cells_m;
  scene.octree_resolution_m = config_.octree_resolution_m;
  scene.block_clearance_m = config_.pick_place.block_clearance_m;
  CollisionWorld world = buildWorld(arm_, scene);
  if (with_held) {
    if (const auto block = held()) attachHeld(world, *block);
  }
  return world;
}

void ArmPlanner::attachHeld(CollisionWorld& world, const Box& block) const {
  Box in_tool = planner_.clearedBox(block);
  in_tool.pose = planner_.nominalGraspInTool();
  world.attachBox(in_tool);
  world.setGripperOpening(std::min(block.size_m.x(), arm_.model->maxGripperOpeningM()));
}

PickPlaceResult ArmPlanner::pick(const WorldState& state, const JointValues& start,
                                 Box block) const {
  if (block.size_m.isZero()) block.size_m = config_.default_block_size_m;
  if (!block.pose.matrix().allFinite()) {
    return failed(Failure::kInvalidInput, "the block's pose is not finite");
  }
  // The abstract state may list the block to pick among the world's blocks: it is the target.
  WorldState others = state;
  others.blocks.clear();
  for (const Box& box : state.blocks) {
    if ((box.pose.translation() - block.pose.translation()).norm() < config_.same_block_m) {
      continue;
    }
    others.blocks.push_back(box);
  }
  PickPlaceResult result;
  try {
    CollisionWorld world = this->world(others, false);
    world.addBox(planner_.clearedBox(block));  // leaves the world when grasped
    std::lock_guard<std::mutex> lock(planning_mutex_);
    result = planner_.planPick(world, start, block);
  } catch (const InputError& error) {
    return failed(Failure::kInvalidInput, error.what());
  }
  result.block = block;
  return result;
}

PickPlaceResult ArmPlanner::place(const WorldState& state, const JointValues& start,
                                  Box block) const {
  const auto in_gripper = held();
  if (block.size_m.isZero()) {
    block.size_m = in_gripper ? in_gripper->size_m : config_.default_block_size_m;
  }
  PickPlaceResult result;
  try {
    CollisionWorld world = this->world(state, false);
    if (in_gripper) attachHeld(world, block);  // the block in the gripper is the one placed
    std::lock_guard<std::mutex> lock(planning_mutex_);
    result = planner_.planPlace(world, start, block);
  } catch (const InputError& error) {
    return failed(Failure::kInvalidInput, error.what());
  }
  result.block = block;
  return result;
}

PickPlaceResult ArmPlanner::moveTo(const WorldState& state, const JointValues& start,
                                   const std::string& name) const {
  const auto named = config_.named_configurations.find(name);
  if (named == config_.named_configurations.end()) {
    std::string known;
    for (const auto& [known_name, q] : config_.named_configurations) {
      known += (known.empty() ? "" : ", ") + known_name;
    }
    return failed(Failure::kInvalidInput,
                  "unknown configuration '" + name + "' (known: " + known + ")");
  }
  try {
    const CollisionWorld world = this->world(state, true);
    std::lock_guard<std::mutex> lock(planning_mutex_);
    return planner_.planMoveTo(world, start, named->second);
  } catch (const InputError& error) {
    return failed(Failure::kInvalidInput, error.what());
  }
}

Status ArmPlanner::checkConfiguration(const WorldState& state, const JointValues& q,
                                      const std::optional<Eigen::Vector3d>& held_size_m) const {
  if (!arm_.model->withinLimits(q)) {
    return {Failure::kInvalidInput, "the configuration is outside the joint limits"};
  }
  std::string contact;
  try {
    CollisionWorld world = this->world(state, false);
    if (held_size_m) {
      Box held;
      held.id = "held_block";
      held.size_m = held_size_m->isZero() ? config_.default_block_size_m : *held_size_m;
      if (!held.size_m.allFinite() || !(held.size_m.minCoeff() > 0.0)) {
        return {Failure::kInvalidInput, "the held block needs three finite sizes > 0"};
      }
      attachHeld(world, held);
    }
    contact = world.firstContact(q);
  } catch (const InputError& error) {
    return {Failure::kInvalidInput, error.what()};
  }
  if (!contact.empty())
    return {Failure::kStartInCollision, "the configuration collides: " + contact};
  return Status::success();
}

void ArmPlanner::hold(const Box& block) {
  std::lock_guard<std::mutex> lock(held_mutex_);
  held_ = block;
}

void ArmPlanner::release() {
  std::lock_guard<std::mutex> lock(held_mutex_);
  held_.reset();
}

std::optional<Box> ArmPlanner::held() const {
  std::lock_guard<std::mutex> lock(held_mutex_);
  return held_;
}

std::vector<Eigen::Vector3d> ArmPlanner::cloudCells(const std::vector<Eigen::Vector3d>& points_m,
                                                    const std::optional<JointValues>& arm_at,
                                                    double self_filter_m) const {
  std::vector<Eigen::Vector3d> points;
  points.reserve(points_m.size());
  for (const auto& p : points_m) {
    if (p.allFinite()) points.push_back(p);
  }
  if (arm_at) {
    // The arm as it stands, with the widest gripper: its own points are no obstacles.
    points = removeRobotPoints(*arm_.model, *arm_at, arm_.model->maxGripperOpeningM(), points,
                               self_filter_m);
  }
  return occupiedCells(points, config_.octree_resolution_m);
}

}  // namespace shoring_arm
