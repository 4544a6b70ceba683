// Pick and place: successful plans and every named failure for a case that causes it.
#include <set>
#include <string>
#include <vector>

#include "shoring_common/log.h"
#include "test_support.h"

namespace shoring_arm::test {
namespace {

class PickPlace : public ::testing::Test {
 protected:
  PickPlacePlanner planner{robot().kinematics, PickPlaceOptions()};
  SceneDescription scene;
  CollisionWorld world() const { return buildWorld(robot(), scene); }
  Eigen::Vector3d tcp(const JointValues& q) const {
    return robot().kinematics->forward(q).translation();
  }
};

TEST_F(PickPlace, PicksABlockFromTheHeap) {
  const Box heap_block = block("a", 0.80, 0.0, 0.05);
  scene.blocks.push_back(heap_block);
  const PickPlaceResult result = planner.planPick(world(), home(), heap_block);
  ASSERT_TRUE(result.success) << result.message;
  ASSERT_EQ(result.segments.size(), 3u);
  EXPECT_EQ(result.segments[0].name, "transfer");
  EXPECT_EQ(result.segments[1].name, "approach");
  EXPECT_EQ(result.segments[2].name, "lift");
  EXPECT_FALSE(result.segments[1].holding_block);
  EXPECT_TRUE(result.segments[2].holding_block);
  EXPECT_DOUBLE_EQ(result.segments[1].gripper_width_m, 0.050);
  // Executed: open before the transfer, grasp at the bottom of the approach, nothing else.
  EXPECT_EQ(result.segments[0].before, GripperCommand::kOpen);
  EXPECT_EQ(result.segments[1].after, GripperCommand::kGrasp);
  int commands = 0;
  for (const auto& segment : result.segments) {
    commands +=
        (segment.before != GripperCommand::kNone) + (segment.after != GripperCommand::kNone);
  }
  EXPECT_EQ(commands, 2);
  // Approach: straight down from 0.10 m above the block centre onto it, gripper down.
  const auto& approach = result.segments[1].path;
  EXPECT_NEAR((tcp(approach.front()) - Eigen::Vector3d(0.80, 0, 0.15)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((tcp(approach.back()) - Eigen::Vector3d(0.80, 0, 0.05)).norm(), 0.0, 1e-6);
  for (const auto& q : approach) {
    EXPECT_NEAR(tcp(q).x(), 0.80, 1e-6);
    EXPECT_NEAR(tcp(q).y(), 0.0, 1e-6);
    EXPECT_NEAR(robot().kinematics->forward(q).linear()(2, 2), -1.0, 1e-6);
  }
  EXPECT_NEAR(tcp(result.segments[2].path.back()).z(), 0.15, 1e-6);
  // Segments join, and each has a timed trajectory ending at its last waypoint.
  for (size_t s = 1; s < result.segments.size(); ++s) {
    EXPECT_LT(jointDistance(result.segments[s - 1].path.back(), result.segments[s].path.front()),
              1e-9);
  }
  for (const auto& segment : result.segments) {
    ASSERT_FALSE(segment.trajectory.empty());
    EXPECT_LT(jointDistance(segment.trajectory.back().positions, segment.path.back()), 1e-12);
  }
  EXPECT_GT(result.durationS(), 1.0);
}

TEST_F(PickPlace, PlacesOntoATwoLevelTowerWithTheBlockHeld) {
  // Level 1: two blocks along the robot's x at y = +-0.25; level 2 across them, 0.65 m ahead.
  scene.blocks = {block("l1_1", 0.90, 0.25, 0.05, M_PI / 2),
                  block("l1_2", 0.90, -0.25, 0.05, M_PI / 2)};
  const PickPlaceResult result = planner.planPlace(world(), transport(), block("b", 0.65, 0, 0.15));
  ASSERT_TRUE(result.success) << result.message;
  ASSERT_EQ(result.segments.size(), 3u);
  EXPECT_EQ(result.segments[1].name, "descend");
  EXPECT_TRUE(result.segments[1].holding_block);
  EXPECT_FALSE(result.segments[2].holding_block);
  EXPECT_DOUBLE_EQ(result.segments[2].gripper_width_m, 0.110);
  // Executed: the gripper opens at the bottom of the descent, and only there.
  EXPECT_EQ(result.segments[1].after, GripperCommand::kOpen);
  int commands = 0;
  for (const auto& segment : result.segments) {
    commands +=
        (segment.before != GripperCommand::kNone) + (segment.after != GripperCommand::kNone);
  }
  EXPECT_EQ(commands, 1);
  EXPECT_STREQ(gripperCommandName(result.segments[1].after), "open");
  EXPECT_NEAR((tcp(result.segments[1].path.back()) - Eigen::Vector3d(0.65, 0, 0.15)).norm(), 0.0,
              1e-6);
}

TEST_F(PickPlace, NoIkSolutionForABlockOutOfReach) {
  const PickPlaceResult result = planner.planPick(world(), home(), block("far", 1.15, 0, 0.05));
  EXPECT_EQ(result.failure, Failure::kNoIkSolution) << result.message;
  EXPECT_NE(result.message.find("1.150"), std::string::npos) << result.message;
}

TEST_F(PickPlace, StartInCollision) {
  const JointValues folded{0.0, 0.0, 2.69, 0.0, 0.0, 0.0};
  const PickPlaceResult result = planner.planPick(world(), folded, block("a", 0.8, 0, 0.05));
  EXPECT_EQ(result.failure, Failure::kStartInCollision) << result.message;
}

TEST_F(PickPlace, PlacingIntoAnotherBlockIsGoalInCollision) {
  scene.blocks = {block("l1", 0.65, 0, 0.05)};
  const PickPlaceResult result = planner.planPlace(world(), transport(), block("b", 0.65, 0, 0.05));
  EXPECT_EQ(result.failure, Failure::kGoalInCollision) << result.message;
  EXPECT_NE(result.message.find("held block with l1"), std::string::npos) << result.message;
}

TEST_F(PickPlace, PlacingIntoAnOctreeObstacleIsGoalInCollision) {
  scene.obstacles = {box("obstacle", {0.65, 0.35, 0.15}, {0.2, 0.2, 0.3})};
  const PickPlaceResult result = planner.planPlace(world(), transport(), block("b", 0.65, 0, 0.05));
  EXPECT_EQ(result.failure, Failure::kGoalInCollision) << result.message;
  EXPECT_NE(result.message.find("octree"), std::string::npos) << result.message;
}

TEST_F(PickPlace, ObstacleInTheGrippersPathIsApproachBlocked) {
  // A small box beside the wrist, above the gripper body at the grasp and below it at the
  // pre-grasp pose: only the straight-line approach sweeps through it.
  const Box heap_block = block("a", 0.65, 0, 0.05);
  scene.blocks = {heap_block};
  CollisionWorld free_world = world();
  scene.blocks.push_back(box("ledge", {0.7075, 0, 0.195}, {0.025, 0.04, 0.01}));
  const PickPlaceResult result = planner.planPick(world(), home(), heap_block);
  EXPECT_EQ(result.failure, Failure::kApproachBlocked) << result.message;
  EXPECT_TRUE(planner.planPick(free_world, home(), heap_block).success);
}

TEST_F(PickPlace, ObstacleOverTheBlocksEndIsRetreatBlocked) {
  // Over the end of the block: the gripper passes, the lifted block does not.
  const Box heap_block = block("a", 0.8, 0, 0.05);
  scene.blocks = {heap_block, box("shelf", {0.8, 0.24, 0.17}, {0.2, 0.08, 0.02})};
  const PickPlaceResult result = planner.planPick(world(), home(), heap_block);
  EXPECT_EQ(result.failure, Failure::kRetreatBlocked) << result.message;
}

TEST_F(PickPlace, TooShortATimeLimitIsPlanningTimedOut) {
  // A wall between the arm and the block makes the transfer a real planning problem.
  const Box heap_block = block("a", 0.8, 0, 0.05);
  scene.blocks = {heap_block};
  scene.obstacles = {box("wall", {0.8, 0.45, 0.55}, {0.5, 0.04, 0.5})};
  const JointValues left{1.4, 1.5, 0.3, 0.0, 0.0, 0.0};
  planner.options().planner.timeout_s = 1e-5;
  planner.options().planner.try_direct = false;
  const PickPlaceResult result = planner.planPick(world(), left, heap_block);
  EXPECT_EQ(result.failure, Failure::kPlanningTimedOut) << result.message;
  planner.options().planner.timeout_s = 5.0;
  const PickPlaceResult patient = planner.planPick(world(), left, heap_block);
  EXPECT_TRUE(patient.success) << patient.message;
}

TEST_F(PickPlace, MalformedBlockIsInvalidInput) {
  Box flat = block("flat", 0.8, 0, 0.05);
  flat.size_m.z() = 0.0;
  EXPECT_EQ(planner.planPick(world(), home(), flat).failure, Failure::kInvalidInput);
  EXPECT_EQ(planner.planPick(world(), {0, 0, 3.0, 0, 0, 0}, block("a", 0.8, 0, 0.05)).failure,
            Failure::kInvalidInput);
}

TEST_F(PickPlace, AFailureIsLoggedThroughTheSharedFacadeAsShoringArm) {
  std::vector<std::string> lines;
  shoring_common::setLogSink([&](shoring_common::LogLevel level, const std::string& component,
                                 const std::string& message) {
    if (level == shoring_common::LogLevel::kInfo) lines.push_back(component + ": " + message);
  });
  Box flat = block("flat", 0.8, 0, 0.05);
  flat.size_m.z() = 0.0;
  planner.planPick(world(), home(), flat);
  shoring_common::setLogSink({});
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("shoring_arm: pick failed (invalid_input)", 0), 0u) << lines[0];
}

TEST_F(PickPlace, MovesToANamedConfiguration) {
  const PickPlaceResult result = planner.planMoveTo(world(), home(), transport());
  ASSERT_TRUE(result.success) << result.message;
  EXPECT_LT(jointDistance(result.final_configuration, transport()), 1e-12);
}

TEST(FailureNames, AreStable) {
  EXPECT_STREQ(failureName(Failure::kNoIkSolution), "no_ik_solution");
  EXPECT_STREQ(failureName(Failure::kStartInCollision), "start_in_collision");
  EXPECT_STREQ(failureName(Failure::kApproachBlocked), "approach_blocked");
  EXPECT_STREQ(failureName(Failure::kGoalInCollision), "goal_in_collision");
  EXPECT_STREQ(failureName(Failure::kPlanningTimedOut), "planning_timed_out");
  EXPECT_STREQ(failureName(Failure::kGraspFailed), "grasp_failed");
  EXPECT_STREQ(failureName(Failure::kGripperUnavailable), "gripper_unavailable");
}

TEST(FailureNames, AreDistinctSnakeCase) {
  std::set<std::string> names;
  for (int i = static_cast<int>(Failure::kNone); i <= static_cast<int>(Failure::kPreempted); ++i) {
    const std::string name = failureName(static_cast<Failure>(i));
    EXPECT_NE(name, "unknown") << i;
    EXPECT_EQ(name.find_first_not_of("abcdefghijklmnopqrstuvwxyz_"), std::string::npos) << name;
    EXPECT_TRUE(names.insert(name).second) << name << " twice";
  }
  EXPECT_EQ(names.size(), 15u);  // none, 7 planning failures, 7 of a request
}

}  // namespace
}  // namespace shoring_arm::test
