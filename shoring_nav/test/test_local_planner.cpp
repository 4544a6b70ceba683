#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "shoring_nav/diff_drive_sim.h"
#include "shoring_nav/global_planner.h"
#include "shoring_nav/local_planner.h"
#include "shoring_nav/navigator.h"
#include "test_util.h"

using namespace shoring_nav;
using shoring_nav_test::fillRect;
using shoring_nav_test::makeMap;

namespace {
constexpr double kDt = 0.05;  // 20 Hz controller

// An 8 m x 4 m room with walls all around.
OccupancyMap room() {
  OccupancyMap map = makeMap(160, 80, 0.05);
  fillRect(map, 0, 0, 160, 1);
  fillRect(map, 0, 79, 160, 80);
  fillRect(map, 0, 0, 1, 80);
  fillRect(map, 159, 0, 160, 80);
  return map;
}

CostmapParams globalParams() {
  CostmapParams p;
  p.footprint = parseFootprint("[[0.25, 0.2], [-0.25, 0.2], [-0.25, -0.2], [0.25, -0.2]]");
  p.inflation_radius_m = 0.55;
  p.cost_scaling_factor = 5.0;
  return p;
}

CostmapParams localParams() {
  CostmapParams p = globalParams();
  p.rolling_window = true;
  p.width_m = 4.0;
  p.height_m = 4.0;
  return p;
}

LaserScan toScan(const DiffDriveSim& sim) {
  LaserScan scan;
  scan.sensor_pose = sim.pose();
  scan.angle_min_rad = sim.laser().angle_min_rad;
  scan.angle_increment_rad =
      (sim.laser().angle_max_rad - sim.laser().angle_min_rad) / (sim.laser().beams - 1);
  scan.range_min_m = sim.laser().range_min_m;
  scan.range_max_m = sim.laser().range_max_m;
  scan.ranges_m = sim.scan();
  return scan;
}
}  // namespace

TEST(FootprintCost, LethalInscribedAndOffMap) {
  Costmap2D c(40, 40, 0.05, 0.0, 0.0, costs::kFree);
  c.setCost(30, 20, costs::kLethal);
  const Polygon fp = circleFootprint(0.2, 16);
  EXPECT_EQ(footprintCost(c, fp, {1.0, 1.0, 0.0}), 0.0);
  EXPECT_EQ(footprintCost(c, fp, {1.32, 1.02, 0.0}), -1.0);  // the edge crosses the lethal cell
  EXPECT_EQ(footprintCost(c, fp, {0.1, 1.0, 0.0}), -2.0);
  c.setCost(20, 20, costs::kInscribed);
  EXPECT_EQ(footprintCost(c, fp, {1.02, 1.02, 0.0}), -1.0);
}

TEST(LocalPlanner, StopsBeforeAnObstacle) {
  // The wall across the room at x = 4.0 m is in the world only: the rolling local costmap
  // learns it from the laser (obstacle_range 2.5 m) while the robot drives towards it.
  OccupancyMap world = room();
  fillRect(world, 80, 0, 82, 80);
  LayeredCostmap costmap(localParams());
  costmap.setStaticMap(room());
  DiffDriveSim sim(world, {2.5, 3.2, 0.5, globalParams().footprint});
  sim.setPose({1.0, 2.0, 0.0});
  LocalPlanner planner;
  std::vector<Pose2D> plan;  // straight through the wall
  for (int k = 0; k <= 60; ++k) plan.push_back({1.0 + 0.1 * k, 2.0, 0.0});
  planner.setPlan(plan);
  double t = 0.0, max_x = 0.0;
  bool stopped = false;
  for (int cycle = 0; cycle < 400 && !stopped; ++cycle, t += kDt) {
    costmap.updateOrigin(sim.pose().x, sim.pose().y);
    costmap.addScan(toScan(sim));
    costmap.update();
    const LocalPlanResult r = planner.computeVelocity(costmap.costmap(), globalParams().footprint,
                                                      sim.pose(), sim.velocity());
    sim.setCommand(r.valid ? r.cmd : Twist2D{}, t);
    sim.step(t, kDt);
    ASSERT_FALSE(sim.inCollision()) << "cycle " << cycle << " at x " << sim.pose().x;
    max_x = std::max(max_x, sim.pose().x);
    stopped = !r.valid && std::abs(sim.velocity().v) < 1e-6;
    if (!r.valid) {
      EXPECT_NE(r.reason.find("no valid trajectory"), std::string::npos) << r.reason;
    }
  }
  EXPECT_TRUE(stopped) << "the planner kept finding commands";
  EXPECT_GT(max_x, 1.3) << "it should have driven towards the wall first";
  EXPECT_LT(max_x, 4.0 - 0.25);
}

TEST(LocalPlanner, FollowsAPlanToTheGoalPose) {
  const OccupancyMap world = room();
  LayeredCostmap costmap(globalParams());
  costmap.setStaticMap(world);
  costmap.update();
  GlobalPlanner global;
  const Pose2D goal{6.5, 3.0, M_PI / 2};
  const PlanResult plan = global.makePlan(costmap.costmap(), {1.0, 1.0, 0.0}, goal);
  ASSERT_TRUE(plan.found()) << plan.reason;
  DiffDriveSim sim(world, {2.5, 3.2, 0.5, globalParams().footprint});
  sim.setPose({1.0, 1.0, 0.0});
  LocalPlanner planner;
  planner.setPlan(plan.poses);
  double t = 0.0;
  int cycle = 0;
  for (; cycle < 1200 && !planner.isGoalReached(sim.pose()); ++cycle, t += kDt) {
    const LocalPlanResult r = planner.computeVelocity(costmap.costmap(), globalParams().footprint,
                                                      sim.pose(), sim.velocity());
    ASSERT_TRUE(r.valid) << "cycle " << cycle << ": " << r.reason;
    sim.setCommand(r.cmd, t);
    sim.step(t, kDt);
    ASSERT_FALSE(sim.inCollision());
  }
  EXPECT_TRUE(planner.isGoalReached(sim.pose())) << sim.pose().x << " " << sim.pose().y;
  EXPECT_LT(distance(sim.pose(), goal), 0.1);
  EXPECT_LT(std::abs(normalizeAngle(sim.pose().yaw - goal.yaw)), 0.1);
  EXPECT_LT(cycle * kDt, 40.0);
}

namespace {
struct World {
  OccupancyMap map = room();
  LayeredCostmap global{globalParams()};
  LayeredCostmap local{localParams()};
  GlobalPlanner planner;
  LocalPlanner controller;
  DiffDriveSim sim{map, {2.5, 3.2, 0.5, globalParams().footprint}};
  World() {
    global.setStaticMap(map);
    local.setStaticMap(map);
  }
  // Runs the navigator until it finishes; returns the final status.
  NavStatus run(Navigator& nav, double seconds, int* collisions) {
    double t = 0.0;
    for (; t < seconds; t += kDt) {
      const LaserScan scan = toScan(sim);
      global.addScan(scan);
      local.addScan(scan);
      const NavOutput out = nav.step(t, sim.pose(), sim.velocity());
      if (out.status == NavStatus::kSucceeded || out.status == NavStatus::kAborted) {
        last_message = out.message;
        return out.status;
      }
      sim.setCommand(out.cmd, t);
      sim.step(t, kDt);
      if (sim.inCollision()) ++*collisions;
      if (std::getenv("NAV_DEBUG") && int(t / kDt) % 20 == 0) {
        std::printf("t %.1f state %s pose %.2f %.2f %.2f cmd %.2f %.2f %s\n", t,
                    navStateName(nav.state()), sim.pose().x, sim.pose().y, sim.pose().yaw,
                    out.cmd.v, out.cmd.w, out.message.c_str());
      }
    }
    return NavStatus::kActive;
  }
  std::string last_message;
};
}  // namespace

TEST(Navigator, DrivesAroundAnObstacleSeenOnlyByTheLaser) {
  World w;
  w.sim.addBox({"crate", {4.0, 2.0, 0.0}, 0.6, 1.2});  // not in the map
  w.sim.setPose({1.0, 2.0, 0.0});
  NavigatorParams params;
  params.planner_frequency = 1.0;
  Navigator nav(params, w.global, w.local, w.planner, w.controller);
  nav.setGoal({7.0, 2.0, 0.0}, 0.0);
  int collisions = 0;
  EXPECT_EQ(w.run(nav, 90.0, &collisions), NavStatus::kSucceeded) << w.last_message;
  EXPECT_EQ(collisions, 0);
  EXPECT_LT(distance(w.sim.pose(), {7.0, 2.0, 0.0}), 0.15);
  EXPECT_EQ(nav.state(), NavState::kIdle);
}

TEST(Navigator, RunsRecoveriesInMoveBaseOrderThenAborts) {
  World w;
  fillRect(w.map, 120, 0, 122, 80);  // the goal side is walled off
  w.global.setStaticMap(w.map);
  w.local.setStaticMap(w.map);
  w.sim.setPose({1.0, 2.0, 0.0});
  NavigatorParams params;
  params.planner_patience = 0.5;
  Navigator nav(params, w.global, w.local, w.planner, w.controller);
  nav.setGoal({7.0, 2.0, 0.0}, 0.0);
  int collisions = 0;
  EXPECT_EQ(w.run(nav, 60.0, &collisions), NavStatus::kAborted);
  EXPECT_NE(w.last_message.find("unreachable"), std::string::npos) << w.last_message;
  const std::vector<RecoveryBehavior> expected(std::begin(kRecoverySequence),
                                               std::end(kRecoverySequence));
  ASSERT_EQ(nav.recoveriesRun().size(), expected.size());
  EXPECT_TRUE(nav.recoveriesRun() == expected);
  EXPECT_EQ(nav.history().front(), 1);
  EXPECT_EQ(nav.history().back(), 9);
  EXPECT_EQ(collisions, 0);
}
