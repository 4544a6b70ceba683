// OMPL planning in the collision world, and the time parameterization.
#include "test_support.h"

namespace shoring_arm::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Arm turned to the left and to the right, both horizontal; a wall in front of the robot
// between them blocks the straight joint-space motion (which sweeps through the front).
const JointValues kLeft{1.4, 1.5, 0.3, 0.0, 0.0, 0.0};
const JointValues kRight{-1.4, 1.5, 0.3, 0.0, 0.0, 0.0};

std::shared_ptr<octomap::OcTree> wallInFront() {
  return makeOctree({box("wall", {0.95, 0.0, 0.7}, {0.1, 0.4, 1.4})}, {}, 0.02);
}

// Every segment is checked at the planner's resolution (what its motion validation ensures).
void expectCollisionFreePath(const CollisionWorld& world, const MotionPlan& plan,
                             const JointValues& start, const JointValues& goal,
                             double resolution_rad = PlannerOptions().resolution_rad) {
  ASSERT_TRUE(plan.success) << plan.message;
  ASSERT_GE(plan.path.size(), 2u);
  EXPECT_LT(jointDistance(plan.path.front(), start), 1e-12);
  EXPECT_LT(jointDistance(plan.path.back(), goal), 1e-9);
  for (size_t k = 1; k < plan.path.size(); ++k) {
    EXPECT_TRUE(world.isMotionValid(plan.path[k - 1], plan.path[k], resolution_rad))
        << "segment " << k;
  }
}

TEST(MotionPlanner, FreeWorldGoesStraight) {
  const CollisionWorld& world = *robot().robot_world;
  const MotionPlan plan = planMotion(world, home(), {transport()}, PlannerOptions());
  expectCollisionFreePath(world, plan, home(), transport());
  EXPECT_EQ(plan.path.size(), 2u);
}

TEST(MotionPlanner, OctreeObstacleBlocksTheStraightMotion) {
  CollisionWorld world = *robot().robot_world;
  ASSERT_TRUE(world.isMotionValid(kLeft, kRight, 0.01));
  world.setOctree(wallInFront());
  ASSERT_TRUE(world.isValid(kLeft));
  ASSERT_TRUE(world.isValid(kRight));
  EXPECT_FALSE(world.isMotionValid(kLeft, kRight, 0.01));
  for (const std::string planner : {"RRTConnect", "BiEST", "KPIECE1", "PRM"}) {
    PlannerOptions options;
    options.planner = planner;
    options.timeout_s = 5.0;
    const MotionPlan plan = planMotion(world, kLeft, {kRight}, options);
    SCOPED_TRACE(planner);
    expectCollisionFreePath(world, plan, kLeft, kRight);
    EXPECT_GT(plan.path.size(), 2u) << planner << " went through the wall";
  }
}

TEST(MotionPlanner, OctreeObstacleOnTheGoalBlocksThePlan) {
  CollisionWorld world = *robot().robot_world;
  const JointValues goal{0.0, kPi / 2, 0.0, 0.0, 0.0, 0.0};  // TCP at (1.187, 0, 0.565)
  ASSERT_TRUE(planMotion(world, home(), {goal}, PlannerOptions()).success);
  world.setOctree(makeOctree({box("pole", {1.0, 0.0, 0.6}, {0.08, 0.08, 1.2})}, {}, 0.02));
  const MotionPlan blocked = planMotion(world, home(), {goal}, PlannerOptions());
  EXPECT_FALSE(blocked.success);
  EXPECT_EQ(blocked.failure, Failure::kGoalInCollision);
  EXPECT_NE(blocked.message.find("octree"), std::string::npos) << blocked.message;
}

TEST(MotionPlanner, TooShortATimeLimitIsReportedAsTimedOut) {
  CollisionWorld world = *robot().robot_world;
  world.setOctree(wallInFront());
  PlannerOptions options;
  options.timeout_s = 1e-5;
  const MotionPlan plan = planMotion(world, kLeft, {kRight}, options);
  EXPECT_FALSE(plan.success);
  EXPECT_EQ(plan.failure, Failure::kPlanningTimedOut) << plan.message;
}

TEST(MotionPlanner, StartAndGoalInCollisionAreNamed) {
  CollisionWorld world = *robot().robot_world;
  const JointValues folded{0.0, 0.0, 2.69, 0.0, 0.0, 0.0};
  EXPECT_EQ(planMotion(world, folded, {home()}, PlannerOptions()).failure,
            Failure::kStartInCollision);
  EXPECT_EQ(planMotion(world, home(), {folded}, PlannerOptions()).failure,
            Failure::kGoalInCollision);
  PlannerOptions unknown;
  unknown.planner = "NoSuchPlanner";
  const MotionPlan bad = planMotion(world, home(), {transport()}, unknown);
  EXPECT_EQ(bad.failure, Failure::kInvalidInput);
  EXPECT_NE(bad.message.find("NoSuchPlanner"), std::string::npos);
}

TEST(TimeParameterization, CollinearWaypointsAreOneRunWithoutStops) {
  const auto& limits = robot().model->limits();
  std::vector<JointValues> line;
  for (int k = 0; k <= 10; ++k) {
    JointValues q = home();
    for (int j = 0; j < kArmDof; ++j) q[j] += 0.1 * k * (j + 1) / 6.0;
    line.push_back(q);
  }
  const auto fine = timeParameterize(line, limits, 0.01);
  const auto coarse = timeParameterize({line.front(), line.back()}, limits, 0.01);
  EXPECT_NEAR(fine.back().time_s, coarse.back().time_s, 1e-9);
  // Halfway the arm moves at cruise speed, not at rest at a waypoint.
  const auto& middle = fine[fine.size() / 2];
  EXPECT_GT(std::abs(middle.velocities[5]), 0.5 * limits[5].velocity_rad_s);
  // A corner stops the arm: there and back takes exactly twice one way.
  const auto corner = timeParameterize({line.front(), line.back(), line.front()}, limits, 0.01);
  EXPECT_NEAR(corner.back().time_s, 2.0 * coarse.back().time_s, 1e-9);
}

TEST(TimeParameterization, RespectsTheJointLimitsAndEndsAtRest) {
  const auto& limits = robot().model->limits();
  const std::vector<JointValues> path = {home(), transport(), kLeft, kRight};
  const auto points = timeParameterize(path, limits, 0.01);
  ASSERT_GT(points.size(), 10u);
  EXPECT_EQ(points.front().time_s, 0.0);
  EXPECT_LT(jointDistance(points.back().positions, kRight), 1e-12);
  for (int j = 0; j < kArmDof; ++j) EXPECT_EQ(points.back().velocities[j], 0.0);
  for (size_t k = 1; k < points.size(); ++k) {
    EXPECT_GT(points[k].time_s, points[k - 1].time_s);
    for (int j = 0; j < kArmDof; ++j) {
      EXPECT_LE(std::abs(points[k].velocities[j]), limits[j].velocity_rad_s + 1e-9);
      EXPECT_LE(std::abs(points[k].accelerations[j]), limits[j].acceleration_rad_s2 + 1e-9);
      // Positions follow the velocities (finite differences within one sample's change).
      const double dt = points[k].time_s - points[k - 1].time_s;
      EXPECT_LE(std::abs(points[k].positions[j] - points[k - 1].positions[j]),
                limits[j].velocity_rad_s * dt + 1e-9);
    }
  }
  // The slowest joint of home -> transport (joint 3, 2.0 rad) needs at least 2.0 / 1.26 s.
  EXPECT_GE(segmentDuration(home(), transport(), limits), 2.0 / 1.26);
  EXPECT_THROW(timeParameterize(path, limits, 0.0), InputError);
}

}  // namespace
}  // namespace shoring_arm::test
