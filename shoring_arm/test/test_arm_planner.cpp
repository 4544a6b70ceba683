// The request planner behind the node: scene assembly, the held block, named configurations,
// cloud cells, configuration checks, typed failures.
#include <limits>

#include "shoring_arm/arm_planner.h"
#include "test_support.h"

namespace shoring_arm::test {
namespace {

ArmPlannerConfig config() {
  ArmPlannerConfig out;
  out.named_configurations = named();
  return out;
}

class Requests : public ::testing::Test {
 protected:
  ArmPlanner planner{robot(), config()};
};

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_F(Requests, APickedBlockListedInTheWorldIsTheTargetOthersStay) {
  WorldState world;
  world.blocks = {block("a", 0.80, 0.0, 0.05), block("b", 0.80, 0.5, 0.05, M_PI / 2)};
  Box target = block("target", 0.83, 0.0, 0.05);  // 3 cm from a: observed and grounded differ
  target.size_m.setZero();                        // the default size
  const PickPlaceResult result = planner.pick(world, home(), target);
  ASSERT_TRUE(result.success) << result.message;
  EXPECT_EQ(result.block.size_m, Eigen::Vector3d(0.10, 0.60, 0.10));
  // Without the rule, block a would stand where the gripper closes.
  ArmPlannerConfig strict = config();
  strict.same_block_m = 0.0;
  const PickPlaceResult blocked = ArmPlanner(robot(), strict).pick(world, home(), target);
  EXPECT_FALSE(blocked.success);
  EXPECT_TRUE(contains(blocked.message, " a")) << blocked.message;
  // Block b, 0.5 m to the side, stays in the world: a pick right next to it collides.
  const PickPlaceResult beside = planner.pick(world, home(), block("c", 0.80, 0.42, 0.05));
  EXPECT_FALSE(beside.success) << "block b was dropped from the world";
}

TEST_F(Requests, APlaceOfAHeldBlockTakesItsSize) {
  Box small = block("small", 0.8, 0.0, 0.05);
  small.size_m = Eigen::Vector3d(0.08, 0.30, 0.10);
  planner.hold(small);
  ASSERT_TRUE(planner.held());
  Box goal = block("goal", 0.65, 0.0, 0.05);
  goal.size_m.setZero();
  const PickPlaceResult placed = planner.place(WorldState(), transport(), goal);
  ASSERT_TRUE(placed.success) << placed.message;
  EXPECT_EQ(placed.block.size_m, small.size_m);
  planner.release();
  EXPECT_FALSE(planner.held());
  EXPECT_EQ(planner.place(WorldState(), transport(), goal).block.size_m,
            Eigen::Vector3d(0.10, 0.60, 0.10));
}

TEST_F(Requests, ANamedMoveCarriesTheHeldBlock) {
  // A ledge where the block's end hangs at transport, clear of the arm itself.
  WorldState world;
  world.obstacles = {box("ledge", {0.5, 0.28, 0.65}, {0.05, 0.05, 0.05})};
  PickPlaceResult free = planner.moveTo(world, home(), "transport");
  EXPECT_TRUE(free.success) << free.message;
  planner.hold(block("a", 0.8, 0.0, 0.05));
  PickPlaceResult carried = planner.moveTo(world, home(), "transport");
  EXPECT_EQ(carried.failure, Failure::kGoalInCollision) << carried.message;
  EXPECT_TRUE(contains(carried.message, "held block")) << carried.message;
  EXPECT_TRUE(planner.world(world, true).hasAttached());
  EXPECT_FALSE(planner.world(world, false).hasAttached());
}

TEST_F(Requests, UnknownNamesAndMalformedBoxesAreInvalidInputNotExceptions) {
  const PickPlaceResult unknown = planner.moveTo(WorldState(), home(), "dance");
  EXPECT_EQ(unknown.failure, Failure::kInvalidInput);
  EXPECT_TRUE(contains(unknown.message, "home, transport")) << unknown.message;
  WorldState world;
  world.obstacles = {box("broken", {1.0, 1.0, 0.5}, {0.1, std::nan(""), 1.0})};
  const PickPlaceResult broken = planner.pick(world, home(), block("a", 0.8, 0, 0.05));
  EXPECT_EQ(broken.failure, Failure::kInvalidInput);
  EXPECT_TRUE(contains(broken.message, "broken")) << broken.message;
  Box lost = block("lost", 0.8, 0, 0.05);
  lost.pose.translation().x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(planner.pick(WorldState(), home(), lost).failure, Failure::kInvalidInput);
}

std::string configError(const ArmPlannerConfig& bad) {
  try {
    ArmPlanner planner(robot(), bad);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

// The shoring tower (two blocks per level, directions alternating from East on level 1) of
// `levels` complete levels, seen from tower position 2 of 8 (the first diagonal) 0.9 m from
// its centre, facing it: the geometry of shoring_grounding and of the reach table.
std::vector<Box> towerFromTheDiagonal(int levels) {
  const double robot_yaw = M_PI / 4 + M_PI;  // at the angle pi/4 around the tower, facing it
  const Eigen::Isometry3d tower = at(0.9, 0.0, 0.0, -robot_yaw);  // the tower in base_link
  std::vector<Box> blocks;
  for (int level = 1; level <= levels; ++level) {
    const bool east = level % 2 == 1;
    for (const double offset : {0.25, -0.25}) {
      const double z = (level - 0.5) * 0.10;
      Box b = east ? block("", offset, 0.0, z) : block("", 0.0, offset, z, M_PI / 2);
      b.id = "block_l" + std::to_string(level) + (offset > 0 ? "_1" : "_2");
      b.pose = tower * b.pose;
      blocks.push_back(b);
    }
  }
  return blocks;
}

TEST_F(Requests, TheHeldBlockInTransportHitsASixLevelTowerFromTheDiagonal) {
  // What the dispatcher asks before a moveTo: the arm as it drives (transport) at the goal.
  WorldState tall;
  tall.blocks = towerFromTheDiagonal(6);
  const Eigen::Vector3d held = Eigen::Vector3d::Zero();  // the default block
  const Status hit = planner.checkConfiguration(tall, transport(), held);
  EXPECT_EQ(hit.failure, Failure::kStartInCollision) << hit.message;
  EXPECT_TRUE(contains(hit.message, "held block with block_l6")) << hit.message;
  // The same tower with an empty gripper, and a tower of three levels with the block held.
  EXPECT_TRUE(planner.checkConfiguration(tall, transport(), std::nullopt).ok());
  WorldState low;
  low.blocks = towerFromTheDiagonal(3);
  EXPECT_TRUE(planner.checkConfiguration(low, transport(), held).ok());
  // The block the node holds plays no part: the request says what is in the gripper.
  planner.hold(block("a", 0.8, 0.0, 0.05));
  EXPECT_TRUE(planner.checkConfiguration(tall, transport(), std::nullopt).ok());
  planner.release();
  // A place from the diagonal onto level 7 starts in the same collision (the reach table's
  // start_in_collision there).
  const PickPlaceResult place = planner.place(tall, transport(), towerFromTheDiagonal(7).back());
  EXPECT_EQ(place.failure, Failure::kStartInCollision) << place.message;
}

TEST_F(Requests, AConfigurationCheckRefusesBadInputByName) {
  JointValues beyond = transport();
  beyond[1] = 100.0;
  const Status outside = planner.checkConfiguration(WorldState(), beyond, std::nullopt);
  EXPECT_EQ(outside.failure, Failure::kInvalidInput);
  EXPECT_TRUE(contains(outside.message, "joint limits")) << outside.message;
  const Status flat =
      planner.checkConfiguration(WorldState(), transport(), Eigen::Vector3d(0.1, 0.0, 0.1));
  EXPECT_EQ(flat.failure, Failure::kInvalidInput);
  WorldState broken;
  broken.obstacles = {box("broken", {1.0, 1.0, 0.5}, {0.1, std::nan(""), 1.0})};
  EXPECT_EQ(planner.checkConfiguration(broken, transport(), std::nullopt).failure,
            Failure::kInvalidInput);
}

TEST(ArmPlannerConfig, EveryNumberIsCheckedAndNamed) {
  EXPECT_EQ(configError(config()), "");
  ArmPlannerConfig bad = config();
  bad.pick_place.planner.timeout_s = std::nan("");
  EXPECT_TRUE(contains(configError(bad), "planning_timeout_s")) << configError(bad);
  bad = config();
  bad.pick_place.planner.planner = "Nope";
  EXPECT_TRUE(contains(configError(bad), "planner: unknown OMPL planner 'Nope'"))
      << configError(bad);
  bad = config();
  bad.pick_place.closed_width_m = 0.2;
  EXPECT_TRUE(contains(configError(bad), "gripper_closed_m")) << configError(bad);
  bad = config();
  bad.default_block_size_m.y() = -0.6;
  EXPECT_TRUE(contains(configError(bad), "block_size_m")) << configError(bad);
  bad = config();
  bad.octree_resolution_m = 0.0;
  EXPECT_TRUE(contains(configError(bad), "octree_resolution_m")) << configError(bad);
  bad = config();
  bad.named_configurations["folded"] = {0, 0, 3.0, 0, 0, 0};
  EXPECT_TRUE(contains(configError(bad), "named_configurations/folded")) << configError(bad);
}

TEST_F(Requests, CloudCellsAreOnePointPerCellWithoutTheArm) {
  const double nan = std::nan("");
  // Two points in one 2 cm cell, one in another, a non-finite one.
  const std::vector<Eigen::Vector3d> points = {
      {1.001, 1.001, 0.501}, {1.009, 1.009, 0.509}, {1.051, 1.001, 0.501}, {nan, 0.0, 0.0}};
  const auto cells = planner.cloudCells(points, std::nullopt, 0.03);
  ASSERT_EQ(cells.size(), 2u);
  for (const auto& cell : cells) {
    // Cell centres on the 2 cm grid.
    for (int k = 0; k < 3; ++k) {
      const double index = cell[k] / 0.02 - 0.5;
      EXPECT_NEAR(index, std::round(index), 1e-6) << cell.transpose();
    }
  }
  // A point on the forearm's top with the arm horizontal goes when the arm's configuration is
  // known.
  const Eigen::Vector3d on_arm(0.80, 0.0, 0.60);
  const JointValues horizontal{0.0, M_PI / 2, 0.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(planner.cloudCells({on_arm}, std::nullopt, 0.03).size(), 1u);
  EXPECT_TRUE(planner.cloudCells({on_arm}, horizontal, 0.03).empty());
  EXPECT_EQ(planner.cloudCells({on_arm}, home(), 0.03).size(), 1u);
  // Cells of a pruned leaf: a full 4 cm cube of points gives all eight 2 cm cells.
  std::vector<Eigen::Vector3d> cube;
  for (double x : {0.01, 0.03}) {
    for (double y : {0.01, 0.03}) {
      for (double z : {1.01, 1.03}) cube.emplace_back(x, y, z);
    }
  }
  EXPECT_EQ(occupiedCells(cube, 0.02).size(), 8u);
}

TEST(PlannerTable, EveryNameIsAcceptedAndNothingElse) {
  ASSERT_EQ(plannerNames().size(), 11u);
  for (const auto& name : plannerNames()) EXPECT_TRUE(checkPlannerName(name).ok()) << name;
  const Status unknown = checkPlannerName("rrtconnect");
  EXPECT_EQ(unknown.failure, Failure::kInvalidInput);
  EXPECT_TRUE(contains(unknown.message, "RRTConnect")) << unknown.message;
}

}  // namespace
}  // namespace shoring_arm::test
