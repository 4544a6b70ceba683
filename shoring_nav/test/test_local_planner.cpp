#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>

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

// One control cycle as move_base runs it: the scan into both costmaps, then the navigator.
NavOutput senseAndStep(const DiffDriveSim& sim, LayeredCostmap& global, LayeredCostmap& local,
                       Navigator& nav, double t) {
  const LaserScan scan = toScan(sim);
  global.addScan(scan);
  local.addScan(scan);
  return nav.step(t, sim.pose(), sim.velocity());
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
  // The outline alone (what the recoveries check): the centre's inscribed cell is no
  // collision, the lethal cell on an edge still is.
  EXPECT_EQ(footprintEdgeCost(c, fp, {1.02, 1.02, 0.0}), 0.0);
  EXPECT_EQ(footprintEdgeCost(c, fp, {1.32, 1.02, 0.0}), -1.0);
  EXPECT_EQ(footprintEdgeCost(c, fp, {0.1, 1.0, 0.0}), -2.0);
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
  // move_base's own four: the back-out is off by default (backout_distance_m 0).
  std::vector<RecoveryBehavior> expected;
  for (const RecoveryBehavior b : kRecoverySequence) {
    if (b != RecoveryBehavior::kBackOut) expected.push_back(b);
  }
  ASSERT_EQ(expected.size(), 4u);
  ASSERT_EQ(nav.recoveriesRun().size(), expected.size());
  EXPECT_TRUE(nav.recoveriesRun() == expected);
  EXPECT_EQ(nav.history().front(), 1);
  EXPECT_EQ(nav.history().back(), 9);
  EXPECT_EQ(collisions, 0);
}

TEST(Navigator, LocalCostmapInItsOwnFrame) {
  // move_base's usual setup: the local costmap in odom, which localization has moved away from
  // map. The scans reach it in odom, the controller gets the plan moved into odom.
  World w;
  CostmapParams odom_params = localParams();
  odom_params.use_static_layer = false;  // the map is drawn only into the map-frame costmap
  LayeredCostmap odom_costmap(odom_params);
  odom_costmap.setStaticMap(w.map);
  w.sim.addBox({"crate", {4.0, 2.0, 0.0}, 0.6, 1.2});
  w.sim.setPose({1.0, 2.0, 0.0});
  const Pose2D odom_from_map{-1.5, 0.7, 0.4};
  NavigatorParams params;
  params.planner_frequency = 1.0;
  Navigator nav(params, w.global, odom_costmap, w.planner, w.controller);
  nav.setGoal({7.0, 2.0, 0.0}, 0.0);
  int collisions = 0;
  bool checked_plan = false;
  NavStatus status = NavStatus::kActive;
  for (double t = 0.0; t < 90.0 && status == NavStatus::kActive; t += kDt) {
    LaserScan scan = toScan(w.sim);
    w.global.addScan(scan);
    scan.sensor_pose = compose(odom_from_map, scan.sensor_pose);
    odom_costmap.addScan(scan);
    const NavOutput out = nav.step(t, w.sim.pose(), w.sim.velocity(), odom_from_map);
    status = out.status;
    if (!checked_plan && !nav.plan().empty()) {
      const Pose2D expected = compose(odom_from_map, nav.plan().front());
      ASSERT_FALSE(w.controller.plan().empty());
      EXPECT_LT(distance(w.controller.plan().front(), expected), 1e-9);
      EXPECT_NEAR(w.controller.plan().front().yaw, expected.yaw, 1e-9);
      checked_plan = true;
    }
    w.sim.setCommand(out.cmd, t);
    w.sim.step(t, kDt);
    if (w.sim.inCollision()) ++collisions;
  }
  EXPECT_TRUE(checked_plan);
  EXPECT_EQ(status, NavStatus::kSucceeded);
  EXPECT_EQ(collisions, 0);
  EXPECT_LT(distance(w.sim.pose(), {7.0, 2.0, 0.0}), 0.15);
}

namespace {
// The mission's robot (shoring_bringup's move_base_mission.yaml): its footprint, goal
// tolerances, the final approach and driving backwards.
CostmapParams missionParams(bool rolling) {
  CostmapParams p = globalParams();
  p.footprint = parseFootprint("[[0.50, 0.37], [-0.44, 0.37], [-0.44, -0.37], [0.50, -0.37]]");
  p.rolling_window = rolling;
  p.width_m = 3.0;
  p.height_m = 3.0;
  return p;
}

constexpr double kMissionXyTolerance = 0.03;   // m
constexpr double kMissionYawTolerance = 0.03;  // rad

LocalPlannerParams missionController(bool final_approach) {
  LocalPlannerParams l;
  l.xy_goal_tolerance = kMissionXyTolerance;
  l.yaw_goal_tolerance = kMissionYawTolerance;
  l.min_vel_x = -0.1;
  l.latch_xy_goal_tolerance = final_approach;
  l.final_approach_distance = final_approach ? 0.7 : 0.0;
  l.command_latency_s = final_approach ? 0.2 : 0.0;
  return l;
}

// A tower block across the way (0.1 m x 0.6 m), in the map as the known objects are; the goal
// 0.9 m from the tower centre faces it, 0.1 m between the footprint's front and the block.
struct TowerSide {
  OccupancyMap map = room();
  LayeredCostmap global{missionParams(false)};
  LayeredCostmap local{missionParams(true)};
  GlobalPlanner planner;
  LocalPlanner controller;
  DiffDriveSim sim{map, {2.5, 3.2, 0.5, missionParams(false).footprint}};
  const Pose2D goal{4.0, 2.0, 0.0};
  explicit TowerSide(bool final_approach) : controller(missionController(final_approach)) {
    fillRect(map, 91, 34, 93, 46);  // x 4.55-4.65 m, y 1.7-2.3 m
    global.setStaticMap(map);
    local.setStaticMap(map);
    sim = DiffDriveSim(map, {2.5, 3.2, 0.5, missionParams(false).footprint});
  }
  NavStatus run(Navigator& nav, double seconds, int* collisions, double* took_s) {
    for (double t = 0.0; t < seconds; t += kDt) {
      const LaserScan scan = toScan(sim);
      global.addScan(scan);
      local.addScan(scan);
      const NavOutput out = nav.step(t, sim.pose(), sim.velocity());
      if (out.status == NavStatus::kSucceeded || out.status == NavStatus::kAborted) {
        *took_s = t;
        return out.status;
      }
      if (std::getenv("NAV_DEBUG") && int(std::lround(t / kDt)) % 10 == 0) {
        std::printf("t %.1f state %s pose %.3f %.3f %.3f cmd %.2f %.2f %s\n", t,
                    navStateName(nav.state()), sim.pose().x, sim.pose().y, sim.pose().yaw,
                    out.cmd.v, out.cmd.w, out.message.c_str());
      }
      sim.setCommand(out.cmd, t);
      sim.step(t, kDt);
      if (sim.inCollision()) ++*collisions;
    }
    return NavStatus::kActive;
  }
};

NavigatorParams missionNavigator() {
  NavigatorParams params;
  params.planner_frequency = 1.0;
  params.oscillation_timeout = 30.0;
  params.goal_approach_distance = 0.8;
  return params;
}
}  // namespace

TEST(FinalApproach, SettlesBesideTheTowerWithinTheMissionTolerances) {
  // From the side, slanted: the rollout scoring alone has to hit 3 cm and 0.03 rad here.
  for (const Pose2D start :
       {Pose2D{2.2, 3.0, -0.3}, Pose2D{2.0, 1.2, 0.9}, Pose2D{3.0, 3.3, 0.0}}) {
    TowerSide w(true);
    w.sim.setPose(start);
    Navigator nav(missionNavigator(), w.global, w.local, w.planner, w.controller);
    nav.setGoal(w.goal, 0.0);
    int collisions = 0;
    double took_s = 0.0;
    EXPECT_EQ(w.run(nav, 120.0, &collisions, &took_s), NavStatus::kSucceeded)
        << "from " << start.x << " " << start.y;
    EXPECT_EQ(collisions, 0);
    EXPECT_LE(distance(w.sim.pose(), w.goal), kMissionXyTolerance + 1e-9);
    EXPECT_LE(std::abs(normalizeAngle(w.sim.pose().yaw - w.goal.yaw)), kMissionYawTolerance + 1e-9);
    EXPECT_TRUE(nav.recoveriesRun().empty()) << "from " << start.x << " " << start.y;
  }
}

TEST(FinalApproach, BacksAwayFromTheTowerToAGoalBehind) {
  // Standing at the tower, the block 0.1 m ahead: turning on the spot would sweep the
  // footprint's corners through it; the way out is backwards.
  TowerSide w(true);
  w.sim.setPose(w.goal);
  Navigator nav(missionNavigator(), w.global, w.local, w.planner, w.controller);
  const Pose2D behind{1.5, 2.2, M_PI};
  nav.setGoal(behind, 0.0);
  int collisions = 0;
  double took_s = 0.0;
  EXPECT_EQ(w.run(nav, 120.0, &collisions, &took_s), NavStatus::kSucceeded);
  EXPECT_EQ(collisions, 0);
  EXPECT_LE(distance(w.sim.pose(), behind), kMissionXyTolerance + 1e-9);
  EXPECT_TRUE(nav.recoveriesRun().empty());
}

TEST(FinalApproach, PositionLatchKeepsTurningOnTheSpot) {
  LocalPlannerParams params = missionController(true);
  LocalPlanner planner(params);
  Costmap2D costmap(100, 100, 0.05, 0.0, 0.0, costs::kFree);
  const Polygon fp = missionParams(false).footprint;
  planner.setPlan({{2.0, 2.5, 0.0}, {2.5, 2.5, 0.0}});
  // 2 cm off: reached; turning 1 rad left to do
  LocalPlanResult r = planner.computeVelocity(costmap, fp, {2.48, 2.5, -1.0}, {});
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.cmd.v, 0.0);
  EXPECT_GT(r.cmd.w, 0.0);
  // drifted to 6 cm while turning: still only turning (latched, within 3 x 3 cm)
  r = planner.computeVelocity(costmap, fp, {2.44, 2.5, -0.5}, {0.0, 0.5});
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.cmd.v, 0.0);
  // a new goal drops the latch
  planner.setPlan({{2.0, 2.5, 0.0}, {3.0, 2.5, 0.0}});
  EXPECT_FALSE(planner.isPositionReached({2.44, 2.5, -0.5}));
  // the same goal again (move_base replans once a second) keeps it
  r = planner.computeVelocity(costmap, fp, {2.98, 2.5, -1.0}, {});
  planner.setPlan({{2.2, 2.5, 0.0}, {3.0, 2.5, 0.0}});
  EXPECT_TRUE(planner.isPositionReached({2.93, 2.5, -0.9}));
}

TEST(Navigator, ReportsTheGoalOnlyOnceTheBaseStands) {
  TowerSide w(true);
  w.sim.setPose({2.5, 2.0, 0.0});
  NavigatorParams params = missionNavigator();
  params.goal_stop_vel = 0.005;
  params.goal_stop_vel_theta = 0.005;
  Navigator nav(params, w.global, w.local, w.planner, w.controller);
  nav.setGoal(w.goal, 0.0);
  NavStatus status = NavStatus::kActive;
  int braking_cycles = 0;
  for (double t = 0.0; t < 120.0 && status == NavStatus::kActive; t += kDt) {
    const NavOutput out = nav.step(t, w.sim.pose(), w.sim.velocity());
    status = out.status;
    if (status == NavStatus::kActive && w.controller.isGoalReached(w.sim.pose())) {
      ++braking_cycles;
      EXPECT_EQ(out.cmd.v, 0.0);
      EXPECT_EQ(out.cmd.w, 0.0);
    }
    w.sim.setCommand(out.cmd, t);
    w.sim.step(t, kDt);
  }
  ASSERT_EQ(status, NavStatus::kSucceeded);
  EXPECT_GT(braking_cycles, 0) << "the base arrived standing: nothing was tested";
  EXPECT_LE(std::abs(w.sim.velocity().v), 0.005);
  EXPECT_LE(std::abs(w.sim.velocity().w), 0.005);
}

TEST(Navigator, PlansFromTheNearestFreeCellWhenTheStartIsInTheInflatedMargin) {
  // The global costmap's coarser cells put an obstacle corner 0.33 m from the base's centre,
  // inside its inscribed radius (0.37 m), though the base stands clear of it: move_base must
  // still plan, from the nearest cell outside the margin.
  TowerSide w(true);
  OccupancyMap global_map = room();
  fillRect(global_map, 60, 47, 61, 48);  // one cell at (3.0, 2.35); the base at (3.0, 2.02)
  w.global.setStaticMap(global_map);
  w.sim.setPose({3.0, 2.02, 0.0});
  Navigator nav(missionNavigator(), w.global, w.local, w.planner, w.controller);
  const Pose2D goal{1.5, 1.5, M_PI};
  nav.setGoal(goal, 0.0);
  int collisions = 0;
  double took_s = 0.0;
  EXPECT_EQ(w.run(nav, 120.0, &collisions, &took_s), NavStatus::kSucceeded);
  EXPECT_EQ(collisions, 0);
  EXPECT_LE(distance(w.sim.pose(), goal), kMissionXyTolerance + 1e-9);
}

namespace {
// The base wedged in a corner: a wall 5 cm ahead of the footprint's front and a block 5 cm
// beside its left side. Every turn on the spot sweeps a front corner through one of them and
// the local planner (without backward samples) has no free trajectory; only a straight run
// backwards, the way the base came in, gives it room to turn.
struct Wedged {
  OccupancyMap map = room();
  LayeredCostmap global{missionParams(false)};
  LayeredCostmap local{missionParams(true)};
  GlobalPlanner planner;
  LocalPlanner controller{LocalPlannerParams{}};  // min_vel_x 0: no backward samples
  DiffDriveSim sim{map, {2.5, 3.2, 0.5, missionParams(false).footprint}};
  const Pose2D start{4.0, 2.0, 0.0};
  const Pose2D goal{1.5, 1.2, M_PI};
  Wedged() {
    fillRect(map, 91, 20, 93, 60);  // the wall ahead: x 4.55-4.65 m, y 1.0-3.0 m
    fillRect(map, 72, 49, 93, 51);  // the block beside: x 3.6-4.65 m, y 2.45-2.55 m
    global.setStaticMap(map);
    local.setStaticMap(map);
    sim = DiffDriveSim(map, {2.5, 3.2, 0.5, missionParams(false).footprint});
    sim.setPose(start);
  }
  // Runs the navigator until it finishes (or 180 s); the final status.
  NavStatus run(Navigator& nav) {
    nav.setGoal(goal, 0.0);
    NavStatus status = NavStatus::kActive;
    for (double t = 0.0; t < 180.0 && status == NavStatus::kActive; t += kDt) {
      const NavOutput out = nav.step(t, sim.pose(), sim.velocity());
      status = out.status;
      sim.setCommand(out.cmd, t);
      sim.step(t, kDt);
      if (sim.inCollision()) ++collisions;
      min_x = std::min(min_x, sim.pose().x);
    }
    return status;
  }
  int collisions = 0;
  double min_x = start.x;
};

NavigatorParams wedgedNavigator(double backout_distance_m) {
  NavigatorParams params;
  params.planner_frequency = 1.0;
  params.controller_patience = 3.0;
  params.oscillation_timeout = 10.0;
  params.recovery_time_limit_s = 10.0;
  params.backout_distance_m = backout_distance_m;
  return params;
}
}  // namespace

TEST(BackOutRecovery, FreesABaseWedgedBesideAWallByBackingOut) {
  Wedged w;
  ASSERT_FALSE(w.sim.inCollision());
  Navigator nav(wedgedNavigator(0.4), w.global, w.local, w.planner, w.controller);
  const NavStatus status = w.run(nav);
  EXPECT_EQ(status, NavStatus::kSucceeded);
  EXPECT_EQ(w.collisions, 0);
  EXPECT_LE(distance(w.sim.pose(), w.goal), 0.1 + 1e-9);
  EXPECT_NE(
      std::find(nav.recoveriesRun().begin(), nav.recoveriesRun().end(), RecoveryBehavior::kBackOut),
      nav.recoveriesRun().end());
  EXPECT_LT(w.min_x, w.start.x - 0.2) << "the base never backed out";
}

TEST(BackOutRecovery, WithoutItTheWedgedBaseGivesUp) {
  // The same wedge with the recovery off (shoring_nav's default): move_base's own recoveries,
  // a rotation blocked at once and the costmap resets, leave it where it is.
  Wedged w;
  Navigator nav(wedgedNavigator(0.0), w.global, w.local, w.planner, w.controller);
  const NavStatus status = w.run(nav);
  EXPECT_EQ(status, NavStatus::kAborted);
  EXPECT_LT(distance(w.sim.pose(), w.start), 0.1);
  EXPECT_EQ(
      std::find(nav.recoveriesRun().begin(), nav.recoveriesRun().end(), RecoveryBehavior::kBackOut),
      nav.recoveriesRun().end());
}

TEST(BackOutRecovery, StopsWhereTheWayBackIsBlockedAndDrivesForwardsWhenBlockedBehind) {
  // A wall 0.2 m behind the footprint's back: the back-out stops short of it. A wall right
  // behind it: the back-out drives forwards instead.
  for (const double wall_gap_m : {0.2, 0.03}) {
    OccupancyMap map = room();
    const Pose2D start{4.0, 2.0, 0.0};
    const unsigned wall_x = unsigned(std::lround((start.x - 0.44 - wall_gap_m) / 0.05)) - 2;
    fillRect(map, wall_x, 0, wall_x + 2, 80);  // ends at x = start - 0.44 - gap
    LayeredCostmap global(missionParams(false));
    LayeredCostmap local(missionParams(true));
    global.setStaticMap(map);
    local.setStaticMap(map);
    GlobalPlanner planner;
    LocalPlanner controller;
    DiffDriveSim sim(map, {2.5, 3.2, 0.5, missionParams(false).footprint});
    sim.setPose(start);
    NavigatorParams params = wedgedNavigator(0.5);
    params.oscillation_timeout = 0.0;
    params.planner_patience = 0.0;
    Navigator nav(params, global, local, planner, controller);
    nav.setGoal({1.0, 2.0, 0.0}, 0.0);  // beyond the wall: no plan, so the recoveries run
    bool backed_out = false;
    for (double t = 0.0; t < 60.0 && !backed_out; t += kDt) {
      const NavOutput out = nav.step(t, sim.pose(), sim.velocity());
      sim.setCommand(out.cmd, t);
      sim.step(t, kDt);
      ASSERT_FALSE(sim.inCollision()) << "gap " << wall_gap_m << " at x " << sim.pose().x;
      backed_out =
          !nav.recoveriesRun().empty() && nav.recoveriesRun().back() == RecoveryBehavior::kBackOut;
    }
    ASSERT_TRUE(backed_out) << "gap " << wall_gap_m;
    if (wall_gap_m > 0.1) {
      EXPECT_LT(sim.pose().x, start.x - 0.05) << "it should have backed out some way";
      EXPECT_GT(sim.pose().x, start.x - 0.2) << "it backed out into the wall's margin";
    } else {
      EXPECT_GT(sim.pose().x, start.x + 0.4) << "blocked behind: it should have driven forwards";
    }
  }
}

namespace {
// Environment 3 of the mission after its first put, in a 10 m x 6 m room at the mission's
// 0.1 m global resolution: the tower at (6, 3) with block c of level 1 North (x 5.7-6.3 m,
// y 3.2-3.3 m) and the floor box under slot (East, 1); the base at tower position 1 facing
// the tower; heap blocks a, b, d at x 1.5 m. The goal is heap position 1 of d, beyond the
// tower: the way starts with a turn beside the tower and passes its north-east corner.
OccupancyMap towerRoom(double resolution_m) {
  const auto cells = [&](double m) { return unsigned(std::lround(m / resolution_m)); };
  OccupancyMap map = makeMap(cells(10.0), cells(6.0), resolution_m);
  fillRect(map, 0, 0, cells(10.0), 1);
  fillRect(map, 0, cells(6.0) - 1, cells(10.0), cells(6.0));
  fillRect(map, 0, 0, 1, cells(6.0));
  fillRect(map, cells(10.0) - 1, 0, cells(10.0), cells(6.0));
  return map;
}

struct TowerRoom {
  OccupancyMap world = towerRoom(0.05);  // what the laser sees and collisions are checked in
  LayeredCostmap global;
  LayeredCostmap local;
  GlobalPlanner planner;
  LocalPlanner controller{missionController(true)};
  DiffDriveSim sim{world, {2.5, 3.2, 0.5, missionParams(false).footprint}};
  const Pose2D start{7.0, 3.0, M_PI};
  const Pose2D goal{2.34, 4.0, M_PI};
  static CostmapParams params(bool rolling, double inflation_radius_m, double scaling) {
    CostmapParams p = missionParams(rolling);
    p.resolution_m = rolling ? 0.05 : 0.1;
    p.inflation_radius_m = inflation_radius_m;
    p.cost_scaling_factor = scaling;
    return p;
  }
  TowerRoom(double inflation_radius_m, double scaling)
      : global(params(false, inflation_radius_m, scaling)),
        local(params(true, inflation_radius_m, scaling)) {
    const std::vector<KnownObject> objects = {{"c", {6.0, 3.25, 0.0}, 0.6, 0.1},
                                              {"floor_box", {6.25, 3.0, 0.0}, 0.08, 0.2},
                                              {"a", {1.5, 1.0, 0.0}, 0.1, 0.6},
                                              {"b", {1.5, 2.0, 0.0}, 0.1, 0.6},
                                              {"d", {1.5, 4.0, 0.0}, 0.1, 0.6}};
    for (const KnownObject& o : objects) sim.addBox(o);
    global.setStaticMap(towerRoom(0.1));
    local.setStaticMap(towerRoom(0.1));
    global.setKnownObjects(objects);
    local.setKnownObjects(objects);
    sim.setPose(start);
  }
};

NavigatorParams missionArrival() {
  NavigatorParams params = missionNavigator();
  params.goal_approach_distance = 0.5;
  params.goal_stop_vel = 0.005;
  params.goal_stop_vel_theta = 0.005;
  return params;
}

struct TowerRun {
  NavStatus status = NavStatus::kActive;
  int collisions = 0;
  std::vector<RecoveryBehavior> recoveries;
  Pose2D end;
};

TowerRun runTowerRoom(double inflation_radius_m, double scaling, double seconds) {
  TowerRoom w(inflation_radius_m, scaling);
  EXPECT_FALSE(w.sim.inCollision());
  Navigator nav(missionArrival(), w.global, w.local, w.planner, w.controller);
  nav.setGoal(w.goal, 0.0);
  TowerRun run;
  for (double t = 0.0; t < seconds && run.status == NavStatus::kActive; t += kDt) {
    const LaserScan scan = toScan(w.sim);
    w.global.addScan(scan);
    w.local.addScan(scan);
    const NavOutput out = nav.step(t, w.sim.pose(), w.sim.velocity());
    run.status = out.status;
    if (std::getenv("NAV_DEBUG") && int(std::lround(t / kDt)) % 20 == 0) {
      std::printf("t %.1f state %s pose %.3f %.3f %.3f cmd %.2f %.2f %s\n", t,
                  navStateName(nav.state()), w.sim.pose().x, w.sim.pose().y, w.sim.pose().yaw,
                  out.cmd.v, out.cmd.w, out.message.c_str());
    }
    w.sim.setCommand(out.cmd, t);
    w.sim.step(t, kDt);
    if (w.sim.inCollision()) {
      ++run.collisions;
      if (std::getenv("NAV_DEBUG")) {
        std::printf("collision t %.2f state %s pose %.3f %.3f %.3f cmd %.2f %.2f\n", t,
                    navStateName(nav.state()), w.sim.pose().x, w.sim.pose().y, w.sim.pose().yaw,
                    out.cmd.v, out.cmd.w);
      }
    }
  }
  run.recoveries = nav.recoveriesRun();
  run.end = w.sim.pose();
  return run;
}

}  // namespace

TEST(MissionInflation, LeavesRoomToTurnBesideTheTower) {
  // With the inflation reaching past the footprint's circumscribed radius (0.62 m), the
  // global path keeps the base far enough from the tower's corner to turn round it.
  const TowerRun run = runTowerRoom(1.0, 3.0, 240.0);
  EXPECT_EQ(run.status, NavStatus::kSucceeded);
  EXPECT_EQ(run.collisions, 0);
  EXPECT_TRUE(run.recoveries.empty()) << run.recoveries.size() << " recoveries";
  EXPECT_LE(distance(run.end, TowerRoom(1.0, 3.0).goal), kMissionXyTolerance + 1e-9);
  EXPECT_LE(std::abs(normalizeAngle(run.end.yaw - M_PI)), kMissionYawTolerance + 1e-9);
}

TEST(MissionInflation, TheNarrowInflationWedgesTheBaseAtTheTowerCorner) {
  // The cause, kept as a test: with shoring_nav's 0.55 m the path passes the corner at about
  // 0.4 m; there every trajectory of the local planner collides and the base stands (for
  // 30 s, until the oscillation timeout starts the recoveries).
  const TowerRun wedged = runTowerRoom(0.55, 10.0, 35.0);
  EXPECT_EQ(wedged.status, NavStatus::kActive);
  EXPECT_LT(distance(wedged.end, {7.0, 3.0, 0.0}), 1.0) << "the base got past the tower";
  EXPECT_LT(distance(wedged.end, {6.3, 3.3, 0.0}), 0.5) << "not beside the tower's corner";
}

TEST(Navigator, StopsWhenAnObstacleAppearsOnTheGoal) {
  // A box appears on the goal while the base drives there (the obstacle fault of the mission):
  // the laser shows it, the replan finds the goal inside it, and the base stops and gives the
  // goal up instead of following the old plan up to the box and wedging itself beside it.
  World w;
  w.sim.setPose({1.0, 2.0, 0.0});
  NavigatorParams params;
  params.planner_frequency = 1.0;
  params.planner_patience = 1.0;
  Navigator nav(params, w.global, w.local, w.planner, w.controller);
  const Pose2D goal{7.0, 2.0, 0.0};
  nav.setGoal(goal, 0.0);
  NavStatus status = NavStatus::kActive;
  std::string message;
  double closest_m = 1e9;
  for (double t = 0.0; t < 120.0 && status == NavStatus::kActive; t += kDt) {
    if (std::abs(t - 2.0) < kDt / 2) w.sim.addBox({"box", goal, 0.3, 0.3});
    const NavOutput out = senseAndStep(w.sim, w.global, w.local, nav, t);
    status = out.status;
    message = out.message;
    w.sim.setCommand(out.cmd, t);
    w.sim.step(t, kDt);
    closest_m = std::min(closest_m, distance(w.sim.pose(), goal));
  }
  EXPECT_EQ(status, NavStatus::kAborted);
  EXPECT_NE(message.find("in an obstacle"), std::string::npos) << message;
  // The laser marks the box from 2.5 m; braking from 0.5 m/s takes 5 cm.
  EXPECT_GT(closest_m, 1.9) << "the base drove on towards the box";
  const std::vector<int>& h = nav.history();
  EXPECT_NE(std::find(h.begin(), h.end(), 16), h.end());
}

namespace {
// The obstacle fault's tower (shoring_bringup's mission_world_8.yaml) in the 10 m x 6 m room:
// level 1 at (6, 3), two blocks 0.1 m x 0.6 m at x 5.75 and 6.25 m, so the tower covers
// 0.6 m x 0.6 m; eight robot positions 1.0 m from its centre, each facing it. At a diagonal
// position the tower's corner lies 0.576 m ahead of the base's centre, 7.6 cm beyond the
// footprint's front (0.50 m) and inside its circumscribed radius (0.62 m): the base cannot
// turn there, it must arrive facing the tower.
struct DiagonalTower {
  OccupancyMap world = towerRoom(0.05);
  LayeredCostmap global{TowerRoom::params(false, 1.0, 3.0)};
  LayeredCostmap local{TowerRoom::params(true, 1.0, 3.0)};
  GlobalPlanner planner;
  LocalPlanner controller{missionController(true)};
  DiffDriveSim sim{world, {2.5, 3.2, 0.5, missionParams(false).footprint}};
  DiagonalTower(const Pose2D& start, bool box) {
    const std::vector<KnownObject> objects = {{"a", {5.75, 3.0, 0.0}, 0.1, 0.6},
                                              {"b", {6.25, 3.0, 0.0}, 0.1, 0.6}};
    for (const KnownObject& o : objects) sim.addBox(o);
    // The obstacle fault's box on position 1, seen by the laser only.
    if (box) sim.addBox({"box", {7.0, 3.0, 0.0}, 0.3, 0.3});
    global.setStaticMap(towerRoom(0.1));
    local.setStaticMap(towerRoom(0.1));
    global.setKnownObjects(objects);
    local.setKnownObjects(objects);
    sim.setPose(start);
  }
};

Pose2D towerPosition(int n) {
  const double angle = (n - 1) * M_PI / 4;  // position 1 east of the tower, anticlockwise
  return {6.0 + std::cos(angle), 3.0 + std::sin(angle), normalizeAngle(angle + M_PI)};
}

// One move onto tower position n; the base carries out each command delay_s late (the
// latency of a real base, of the simulator's command topic), in whole controller cycles.
struct DiagonalRun {
  NavStatus status = NavStatus::kActive;
  std::string message;
  int collisions = 0;
  std::vector<RecoveryBehavior> recoveries;
  Pose2D end;
  double seconds = 0.0;
};

DiagonalRun runDiagonal(const Pose2D& start, int n, bool box, double delay_s) {
  DiagonalTower w(start, box);
  EXPECT_FALSE(w.sim.inCollision());
  Navigator nav(missionArrival(), w.global, w.local, w.planner, w.controller);
  nav.setGoal(towerPosition(n), 0.0);
  const int delay_cycles = int(std::lround(delay_s / kDt));
  std::deque<Twist2D> pending(std::size_t(delay_cycles), Twist2D{});
  DiagonalRun run;
  double t = 0.0;
  for (; t < 180.0 && run.status == NavStatus::kActive; t += kDt) {
    const NavOutput out = senseAndStep(w.sim, w.global, w.local, nav, t);
    run.status = out.status;
    run.message = out.message;
    if (std::getenv("NAV_DEBUG") && int(std::lround(t / kDt)) % 20 == 0) {
      std::printf("n %d t %.1f state %s pose %.3f %.3f %.3f cmd %.2f %.2f %s\n", n, t,
                  navStateName(nav.state()), w.sim.pose().x, w.sim.pose().y, w.sim.pose().yaw,
                  out.cmd.v, out.cmd.w, out.message.c_str());
    }
    pending.push_back(out.cmd);
    w.sim.setCommand(pending.front(), t);
    pending.pop_front();
    w.sim.step(t, kDt);
    if (w.sim.inCollision()) ++run.collisions;
  }
  run.recoveries = nav.recoveriesRun();
  run.end = w.sim.pose();
  run.seconds = t;
  return run;
}

// Positions 2, 4, 6 and 8, with and without the obstacle fault's box on position 1, from the
// heap positions (west, facing the heap) and from the far side (east).
void expectEveryDiagonalReached(double delay_s) {
  const Pose2D starts[] = {{2.34, 3.0, M_PI}, {2.34, 4.0, M_PI}, {8.5, 4.5, M_PI}};
  const char* only = std::getenv("DIAGONAL_ONLY");  // "start,n,box" to run one case
  for (int box = 0; box <= 1; ++box)
    for (int si = 0; si < 3; ++si) {
      for (int n : {2, 4, 6, 8}) {
        if (only &&
            std::to_string(si) + "," + std::to_string(n) + "," + std::to_string(box) != only)
          continue;
        if (box && si == 2) continue;  // the box stands in the way east
        const DiagonalRun run = runDiagonal(starts[si], n, box, delay_s);
        const Pose2D goal = towerPosition(n);
        const std::string where = "position " + std::to_string(n) + " from start " +
                                  std::to_string(si) + (box ? " with the box" : "") +
                                  ", command delay " + std::to_string(delay_s) +
                                  " s: " + run.message;
        EXPECT_EQ(run.status, NavStatus::kSucceeded) << where;
        EXPECT_EQ(run.collisions, 0) << where;
        EXPECT_TRUE(run.recoveries.empty()) << where;
        EXPECT_LE(distance(run.end, goal), kMissionXyTolerance + 1e-9) << where;
        EXPECT_LE(std::abs(normalizeAngle(run.end.yaw - goal.yaw)), kMissionYawTolerance + 1e-9)
            << where;
      }
    }
}
}  // namespace

TEST(DiagonalTowerPosition, TheBaseArrivesFacingTheTowerAtEveryDiagonalPosition) {
  // With the final approach no longer than the straight run (0.5 m), a base that passed the
  // run's start a few centimetres out was left to the rollouts, which turned it onto position
  // 2 sideways (from the heap position at y 4 with the box): there it cannot turn.
  expectEveryDiagonalReached(0.0);
}

TEST(DiagonalTowerPosition, TheBaseArrivesWithItsCommandsDelayed) {
  expectEveryDiagonalReached(0.1);
  expectEveryDiagonalReached(0.2);
}
