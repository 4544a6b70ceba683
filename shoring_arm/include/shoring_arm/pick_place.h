// Pick and place of a block (thesis 4.3.2 / 4.4.2): the gripper points down and grasps the
// block in its middle, fingers across its width. A pick is: free motion to the pre-grasp pose
// above the block, straight-line approach down, close, straight-line lift with the block held.
// A place is the same with the block held: free motion above the goal, straight-line descent,
// open, straight-line retreat up. Every failure is named (see Failure).
#pragma once

#include <string>
#include <vector>

#include "shoring_arm/kinematics.h"
#include "shoring_arm/motion_planner.h"
#include "shoring_arm/trajectory.h"

namespace shoring_arm {

struct PickPlaceOptions {
  PlannerOptions planner;
  double approach_distance_m = 0.10;   // pre-grasp / pre-place height above the grasp pose
  double retreat_distance_m = 0.10;    // lift / retreat height
  double cartesian_step_m = 0.01;      // IK step along the straight lines
  double max_joint_step_rad = 0.3;     // larger jumps between two line steps: not continuous
  double open_width_m = 0.110;         // the thesis opens the WSG 50 to 110 mm
  double closed_width_m = 0.050;       // ... and closes it to 50 mm (on a block: its width)
  double grasp_height_offset_m = 0.0;  // TCP above the block centre when grasping
  double block_clearance_m = 0.001;    // blocks are shrunk by this on every side so that a block
                                       // resting on another does not count as a collision
  double sample_period_s = 0.05;       // trajectory sampling
};

// What the gripper does next to a segment when a plan is executed: a pick opens before its
// transfer and grasps after its approach; a place opens after its descent.
enum class GripperCommand { kNone, kOpen, kGrasp };

// "none", "open", "grasp".
const char* gripperCommandName(GripperCommand command);

struct PlannedSegment {
  std::string name;               // "transfer", "approach", "lift", "descend", "retreat", ...
  std::vector<JointValues> path;  // waypoints
  std::vector<TrajectoryPoint> trajectory;
  double gripper_width_m = 0.0;  // gripper width after this segment
  bool holding_block = false;    // the block is in the gripper during this segment
  GripperCommand before = GripperCommand::kNone;  // gripper command before the motion
  GripperCommand after = GripperCommand::kNone;   // gripper command after the motion
};

struct PickPlaceResult {
  bool success = false;
  Failure failure = Failure::kNone;
  std::string message;
  std::vector<PlannedSegment> segments;
  double planning_time_s = 0.0;
  JointValues final_configuration{};
  size_t waypointCount() const;
  double durationS() const;
};

class PickPlacePlanner {
 public:
  PickPlacePlanner(std::shared_ptr<const ArmKinematics> kinematics, PickPlaceOptions options);

  const PickPlaceOptions& options() const { return options_; }
  PickPlaceOptions& options() { return options_; }

  // The tool poses that grasp a block with centre pose `block` (base frame): gripper down,
  // tool x along the block's x (its width), both wrist turns (the gripper is symmetric).
  std::vector<Eigen::Isometry3d> graspPoses(const Eigen::Isometry3d& block) const;

  // Picks `block` (base frame). If the world holds an object with the block's id it is the
  // block itself: it leaves the world when grasped. `world` is not changed.
  PickPlaceResult planPick(const CollisionWorld& world, const JointValues& start,
                           const Box& block) const;

  // Places the held block of size block.size_m at block.pose. If `world` has no block attached,
  // the block is taken as grasped in its middle (the nominal grasp).
  PickPlaceResult planPlace(const CollisionWorld& world, const JointValues& start,
                            const Box& block) const;

  // Free motion to a configuration (e.g. a named one).
  PickPlaceResult planMoveTo(const CollisionWorld& world, const JointValues& start,
                             const JointValues& goal) const;

  // The block's pose in the tool frame for the nominal grasp.
  Eigen::Isometry3d nominalGraspInTool() const;
  // The block box as the collision world uses it (shrunk by the clearance).
  Box clearedBox(const Box& block) const;

 private:
  struct LinePlan {
    bool ok = false;
    std::vector<JointValues> path;
  };
  // Straight line of the tool from `from` (reached with q_from) by `offset_m` in the base frame.
  LinePlan line(const CollisionWorld& world, const JointValues& q_from,
                const Eigen::Isometry3d& from, const Eigen::Vector3d& offset_m) const;
  PickPlaceResult run(const CollisionWorld& world, const JointValues& start, const Box& block,
                      bool pick) const;
  void finish(PickPlaceResult& result) const;

  std::shared_ptr<const ArmKinematics> kinematics_;
  PickPlaceOptions options_;
};

}  // namespace shoring_arm
