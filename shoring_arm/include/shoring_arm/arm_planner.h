// The arm planner behind the arm_planner node, free of ROS: a request (pick, place or named
// move) with the world it happens in, all in the planning frame, becomes a plan or a typed
// Failure. It assembles the collision world of each request (floor, the abstract state's
// blocks, obstacle boxes and cloud cells in an octree, the target block), carries the block
// held after an executed pick as part of the arm, and knows the named configurations.
#pragma once

#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "shoring_arm/pick_place.h"
#include "shoring_arm/scene.h"

namespace shoring_arm {

// The world of one request, in the planning frame.
struct WorldState {
  std::vector<Box> blocks;                     // the abstract state's blocks (exact boxes)
  std::vector<Box> obstacles;                  // obstacle boxes (octree cells)
  std::vector<Eigen::Vector3d> cloud_cells_m;  // occupied cells of the latest cloud (octree)
};

struct ArmPlannerConfig {
  PickPlaceOptions pick_place;
  Eigen::Vector3d default_block_size_m{0.10, 0.60, 0.10};  // a request's block of size zero
  double octree_resolution_m = 0.02;
  // A world block whose centre is this close to a pick's target is the target itself (two
  // blocks cannot lie closer than half the smallest edge, 0.05 m for the 0.10 m blocks; the
  // observed and the grounded pose of one block differ by a few centimetres).
  double same_block_m = 0.05;
  NamedConfigurations named_configurations;

  // Throws InputError naming the field (as the node's parameter is named) of a value that is
  // not finite or out of range, or an unknown planner.
  void validate(const RobotModel& model) const;
};

class ArmPlanner {
 public:
  // Throws InputError when the configuration is unusable (see ArmPlannerConfig::validate).
  ArmPlanner(Arm arm, ArmPlannerConfig config);

  const Arm& arm() const { return arm_; }
  const ArmPlannerConfig& config() const { return config_; }
  const PickPlacePlanner& pickPlacePlanner() const { return planner_; }

  // Pick of `block` (its pose; size zero: the default size). A world block within
  // same_block_m of it is the block itself. A held block does not count: the gripper opens
  // before the pick. The result's `block` is the block as planned.
  PickPlaceResult pick(const WorldState& world, const JointValues& start, Box block) const;
  // Place of the held block at block.pose (size zero: the held block's, else the default); with
  // no block held, a block in the nominal grasp.
  PickPlaceResult place(const WorldState& world, const JointValues& start, Box block) const;
  // Free motion to a named configuration, carrying the held block.
  PickPlaceResult moveTo(const WorldState& world, const JointValues& start,
                         const std::string& name) const;

  // Whether the arm standing at `q` is free of itself, the floor and the world, with a block in
  // the nominal grasp when `held_size_m` is given (zero: the default size), whatever the node
  // holds: the start check of a plan, asked of a configuration at a base pose the robot has
  // not reached yet. kStartInCollision names the first contact, kInvalidInput a q outside the
  // limits or a malformed box.
  Status checkConfiguration(const WorldState& world, const JointValues& q,
                            const std::optional<Eigen::Vector3d>& held_size_m) const;

  // The block in the gripper, set after an executed pick and cleared after an executed place.
  void hold(const Box& block);
  void release();
  std::optional<Box> held() const;

  // The occupied octree cells of a cloud (one point per cell), without the points within
  // self_filter_m of the arm when its configuration is known.
  std::vector<Eigen::Vector3d> cloudCells(const std::vector<Eigen::Vector3d>& points_m,
                                          const std::optional<JointValues>& arm_at,
                                          double self_filter_m) const;

  // The collision world of a request (for tests and markers): floor, blocks, octree, and the
  // held block attached when `with_held`. Throws InputError on a malformed box.
  CollisionWorld world(const WorldState& state, bool with_held) const;

 private:
  // Attaches `block` to the tool at the nominal grasp (cleared as the planner clears blocks)
  // and opens the fingers to its width, as the gripper holds it.
  void attachHeld(CollisionWorld& world, const Box& block) const;

  Arm arm_;
  ArmPlannerConfig config_;
  PickPlacePlanner planner_;
  mutable std::mutex held_mutex_;
  std::optional<Box> held_;
  mutable std::mutex planning_mutex_;  // one plan at a time (the node serves two actions)
};

}  // namespace shoring_arm
