#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "shoring_nav/costmap.h"
#include "shoring_nav/global_planner.h"
#include "test_util.h"

using namespace shoring_nav;

namespace {
const double kSqrt2 = std::sqrt(2.0);

// Independent reference: Bellman-Ford relaxation of the same edge costs until nothing changes.
double referenceCost(const Costmap2D& c, const GlobalPlanner& planner, unsigned s, unsigned g) {
  const int w = c.width(), h = c.height();
  std::vector<double> dist(c.data().size(), std::numeric_limits<double>::infinity());
  dist[s] = 0.0;
  bool changed = true;
  while (changed) {
    changed = false;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const double wi = planner.cellWeight(c.cost(x, y));
        if (wi < 0 || std::isinf(dist[y * w + x])) continue;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if ((!dx && !dy) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
            const double wj = planner.cellWeight(c.cost(nx, ny));
            if (wj < 0) continue;
            const double d = dist[y * w + x] + std::hypot(dx, dy) * (wi + wj) / 2;
            if (d < dist[ny * w + nx] - 1e-9) {
              dist[ny * w + nx] = d;
              changed = true;
            }
          }
        }
      }
    }
  }
  return dist[g];
}

Pose2D cellCentre(const Costmap2D& c, unsigned x, unsigned y, double yaw = 0.0) {
  Pose2D p;
  c.mapToWorld(x, y, p.x, p.y);
  p.yaw = yaw;
  return p;
}
}  // namespace

TEST(GlobalPlanner, StraightAndDiagonalCostsOnAFreeGrid) {
  const Costmap2D c(10, 10, 0.1, 0.0, 0.0, costs::kFree);
  for (bool dijkstra : {true, false}) {
    GlobalPlannerParams params;
    params.use_dijkstra = dijkstra;
    GlobalPlanner planner(params);
    PlanResult r = planner.makePlan(c, cellCentre(c, 0, 0), cellCentre(c, 9, 0, 1.0));
    ASSERT_TRUE(r.found()) << r.reason;
    EXPECT_NEAR(r.grid_cost, 9 * 50.0, 1e-3);
    EXPECT_NEAR(r.length_m, 0.9, 1e-9);
    EXPECT_DOUBLE_EQ(r.poses.back().yaw, 1.0) << "the goal keeps its orientation";
    r = planner.makePlan(c, cellCentre(c, 0, 0), cellCentre(c, 9, 9));
    ASSERT_TRUE(r.found());
    EXPECT_NEAR(r.grid_cost, 9 * kSqrt2 * 50.0, 1e-3);
    EXPECT_EQ(r.cells.size(), 10u);
  }
}

TEST(GlobalPlanner, OptimalOnRandomCostGrids) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> cost(0, 252), coin(0, 9);
  for (int trial = 0; trial < 20; ++trial) {
    Costmap2D c(17, 13, 0.05, 0.0, 0.0, costs::kFree);
    for (auto& v : c.data()) v = coin(rng) == 0 ? costs::kLethal : (coin(rng) < 4 ? cost(rng) : 0);
    c.setCost(0, 0, 0);
    c.setCost(16, 12, 0);
    for (bool dijkstra : {true, false}) {
      GlobalPlannerParams params;
      params.use_dijkstra = dijkstra;
      GlobalPlanner planner(params);
      const PlanResult r = planner.makePlan(c, cellCentre(c, 0, 0), cellCentre(c, 16, 12));
      const double ref = referenceCost(c, planner, c.index(0, 0), c.index(16, 12));
      if (std::isinf(ref)) {
        EXPECT_EQ(r.status, PlanStatus::kGoalUnreachable);
        continue;
      }
      ASSERT_TRUE(r.found()) << "trial " << trial << ": " << r.reason;
      EXPECT_NEAR(r.grid_cost, ref, 1e-3 * ref) << "trial " << trial << " dijkstra " << dijkstra;
      // The grid path itself has that cost.
      double sum = 0.0;
      for (std::size_t k = 1; k < r.cells.size(); ++k) {
        const int ax = r.cells[k - 1] % 17, ay = r.cells[k - 1] / 17;
        const int bx = r.cells[k] % 17, by = r.cells[k] / 17;
        ASSERT_LE(std::max(std::abs(ax - bx), std::abs(ay - by)), 1);
        sum += std::hypot(ax - bx, ay - by) *
               (planner.cellWeight(c.cost(ax, ay)) + planner.cellWeight(c.cost(bx, by))) / 2;
      }
      EXPECT_NEAR(sum, r.grid_cost, 1e-3 * ref);
    }
  }
}

TEST(GlobalPlanner, PrefersCheapDetourOverExpensiveBand) {
  Costmap2D c(21, 11, 0.1, 0.0, 0.0, costs::kFree);
  for (unsigned y = 0; y < 9; ++y) c.setCost(10, y, 200);  // expensive band, free gap at y >= 9
  GlobalPlanner planner;
  const PlanResult r = planner.makePlan(c, cellCentre(c, 2, 2), cellCentre(c, 18, 2));
  ASSERT_TRUE(r.found());
  bool crossed_band = false;
  for (uint32_t cell : r.cells) crossed_band = crossed_band || c.data()[cell] == 200;
  EXPECT_FALSE(crossed_band) << "cost " << r.grid_cost;
  // The cost factor decides: with cost_factor 0 the band is as cheap as free space.
  GlobalPlannerParams flat;
  flat.cost_factor = 0.0;
  GlobalPlanner flat_planner(flat);
  const PlanResult straight = flat_planner.makePlan(c, cellCentre(c, 2, 2), cellCentre(c, 18, 2));
  EXPECT_NEAR(straight.grid_cost, 16 * 50.0, 1e-3);
}

namespace {
// A 4 m x 2 m room split by a wall at x = 2 m with a gap of gap_m in it; inflated for a round
// robot of radius robot_radius_m.
LayeredCostmap wallWithGap(double gap_m, double robot_radius_m) {
  OccupancyMap map = shoring_nav_test::makeMap(80, 40, 0.05);
  const unsigned gap_cells = static_cast<unsigned>(std::lround(gap_m / 0.05));
  const unsigned g0 = 20 - gap_cells / 2;
  shoring_nav_test::fillRect(map, 40, 0, 41, g0);
  shoring_nav_test::fillRect(map, 40, g0 + gap_cells, 41, 40);
  CostmapParams params;
  params.footprint = circleFootprint(robot_radius_m, 32);
  params.inflation_radius_m = robot_radius_m + 0.3;
  params.use_obstacle_layer = false;
  LayeredCostmap costmap(params);
  costmap.setStaticMap(map);
  costmap.update();
  return costmap;
}
}  // namespace

TEST(GlobalPlanner, NoPathThroughGapNarrowerThanFootprint) {
  GlobalPlanner planner;
  const LayeredCostmap narrow = wallWithGap(0.40, 0.25);  // needs 2 * 0.25 m, has 0.40 m
  PlanResult r = planner.makePlan(narrow.costmap(), {0.5, 1.0, 0.0}, {3.5, 1.0, 0.0});
  EXPECT_EQ(r.status, PlanStatus::kGoalUnreachable);
  EXPECT_NE(r.reason.find("unreachable"), std::string::npos) << r.reason;
  const LayeredCostmap wide = wallWithGap(0.80, 0.25);
  r = planner.makePlan(wide.costmap(), {0.5, 1.0, 0.0}, {3.5, 1.0, 0.0});
  ASSERT_TRUE(r.found()) << r.reason;
  for (const Pose2D& p : r.poses) {
    unsigned mx, my;
    ASSERT_TRUE(wide.costmap().worldToMap(p.x, p.y, mx, my));
    EXPECT_LT(wide.costmap().cost(mx, my), costs::kInscribed);
  }
}

TEST(GlobalPlanner, ReasonsForNoPath) {
  const LayeredCostmap room = wallWithGap(0.0, 0.2);  // a closed wall
  GlobalPlanner planner;
  PlanResult r = planner.makePlan(room.costmap(), {2.02, 1.0, 0.0}, {3.5, 1.0, 0.0});
  EXPECT_EQ(r.status, PlanStatus::kStartInObstacle);
  EXPECT_NE(r.reason.find("start (2.020, 1.000) is in an obstacle"), std::string::npos) << r.reason;
  r = planner.makePlan(room.costmap(), {0.5, 1.0, 0.0}, {1.9, 1.0, 0.0});
  EXPECT_EQ(r.status, PlanStatus::kGoalInObstacle);
  EXPECT_NE(r.reason.find("goal (1.900, 1.000) is in an obstacle"), std::string::npos) << r.reason;
  r = planner.makePlan(room.costmap(), {0.5, 1.0, 0.0}, {3.5, 1.0, 0.0});
  EXPECT_EQ(r.status, PlanStatus::kGoalUnreachable);
  r = planner.makePlan(room.costmap(), {-0.5, 1.0, 0.0}, {0.5, 1.0, 0.0});
  EXPECT_EQ(r.status, PlanStatus::kStartOutsideMap);
  r = planner.makePlan(room.costmap(), {0.5, 1.0, 0.0}, {0.5, 7.0, 0.0});
  EXPECT_EQ(r.status, PlanStatus::kGoalOutsideMap);
}

TEST(GlobalPlanner, ToleranceReplacesABlockedGoal) {
  const LayeredCostmap room = wallWithGap(0.0, 0.2);
  GlobalPlanner planner;
  const Pose2D goal{1.9, 1.0, 0.5};
  PlanResult r = planner.makePlan(room.costmap(), {0.5, 1.0, 0.0}, goal, 0.3);
  ASSERT_TRUE(r.found()) << r.reason;
  EXPECT_LE(distance(r.poses.back(), goal), 0.3);
  EXPECT_LT(r.poses.back().x, 1.9);
  EXPECT_DOUBLE_EQ(r.poses.back().yaw, 0.5);
  r = planner.makePlan(room.costmap(), {0.5, 1.0, 0.0}, goal, 0.05);
  EXPECT_EQ(r.status, PlanStatus::kGoalInObstacle);
}

TEST(GlobalPlanner, ToleranceWiderThanTheMapSearchesTheMapOnce) {
  // 4 m x 2 m (80 x 40 cells, diagonal 4.5 m); the goal lies behind a closed wall, so only a
  // cell on the start's side of the wall, nearest to the goal, can stand in for it.
  const LayeredCostmap room = wallWithGap(0.0, 0.2);
  const std::size_t cells = room.costmap().width() * room.costmap().height();
  GlobalPlanner planner;
  const Pose2D start{0.5, 1.0, 0.0}, goal{3.5, 1.0, 0.0};
  for (const double tolerance_m : {5.0, 1e5, 1e300, std::numeric_limits<double>::infinity()}) {
    const PlanResult r = planner.makePlan(room.costmap(), start, goal, tolerance_m);
    ASSERT_TRUE(r.found()) << tolerance_m << ": " << r.reason;
    EXPECT_EQ(r.tolerance_cells, cells) << tolerance_m;
    EXPECT_LT(r.poses.back().x, 2.0) << tolerance_m;  // on the start's side of the wall
    EXPECT_GT(r.poses.back().x, 1.4) << tolerance_m;  // as near to the goal as it gets there
  }
  // A tolerance within the map looks only at its square: 2 * ceil(0.3 / 0.05) + 1 cells a side.
  const PlanResult near = planner.makePlan(room.costmap(), start, goal, 0.3);
  EXPECT_EQ(near.tolerance_cells, 13u * 13u);
  EXPECT_EQ(near.status, PlanStatus::kGoalUnreachable);
  // Next to the map's corner the square is clipped to the map.
  const PlanResult corner = planner.makePlan(room.costmap(), start, {0.01, 0.01, 0.0}, 0.3);
  EXPECT_EQ(corner.tolerance_cells, 7u * 7u);
}

TEST(GlobalPlanner, SmoothingShortensWithoutLeavingFreeSpace) {
  const LayeredCostmap wide = wallWithGap(0.9, 0.2);
  GlobalPlannerParams raw_params;
  raw_params.smooth_path = false;
  GlobalPlanner raw(raw_params), smooth;
  const PlanResult a = raw.makePlan(wide.costmap(), {0.4, 0.3, 0.0}, {3.6, 1.7, 0.0});
  const PlanResult b = smooth.makePlan(wide.costmap(), {0.4, 0.3, 0.0}, {3.6, 1.7, 0.0});
  ASSERT_TRUE(a.found() && b.found());
  EXPECT_LT(b.waypoints.size(), a.waypoints.size());
  EXPECT_LE(b.length_m, a.length_m + 1e-9);
  // Unsmoothed: one pose per grid cell (the real start and goal may add one each).
  EXPECT_GE(a.poses.size(), a.cells.size());
  EXPECT_LE(a.poses.size(), a.cells.size() + 2);
  EXPECT_NEAR(b.poses.front().x, 0.4, 1e-12);
  EXPECT_NEAR(b.poses.back().y, 1.7, 1e-12);
  // Every segment of the smoothed path stays out of lethal and inscribed cells.
  for (std::size_t k = 1; k < b.poses.size(); ++k) {
    for (int s = 0; s <= 20; ++s) {
      const double t = s / 20.0;
      unsigned mx, my;
      wide.costmap().worldToMap(b.poses[k - 1].x + t * (b.poses[k].x - b.poses[k - 1].x),
                                b.poses[k - 1].y + t * (b.poses[k].y - b.poses[k - 1].y), mx, my);
      EXPECT_LT(wide.costmap().cost(mx, my), costs::kInscribed);
    }
  }
}

TEST(GlobalPlanner, PosesOnePerCellAlongTheSmoothedPath) {
  // As navfn's plan: poses at the costmap's resolution, here on the smoothed polyline.
  const LayeredCostmap wide = wallWithGap(0.9, 0.2);
  GlobalPlanner planner;
  const double res = wide.costmap().resolution();
  const PlanResult r = planner.makePlan(wide.costmap(), {0.4, 0.3, 0.0}, {3.6, 1.7, 0.4});
  ASSERT_TRUE(r.found()) << r.reason;
  ASSERT_GE(r.waypoints.size(), 3u) << "the path bends through the gap";
  std::size_t expected = 1;
  for (std::size_t k = 1; k < r.waypoints.size(); ++k) {
    const double dx = r.waypoints[k].x - r.waypoints[k - 1].x;
    const double dy = r.waypoints[k].y - r.waypoints[k - 1].y;
    expected +=
        std::max<std::size_t>(1, std::ceil(std::max(std::abs(dx), std::abs(dy)) / res - 1e-6));
  }
  EXPECT_EQ(r.poses.size(), expected);
  EXPECT_GT(r.poses.size(), r.length_m / res * 0.7) << "about one pose per cell";
  for (std::size_t k = 1; k < r.poses.size(); ++k) {
    const double dx = r.poses[k].x - r.poses[k - 1].x, dy = r.poses[k].y - r.poses[k - 1].y;
    EXPECT_LE(std::max(std::abs(dx), std::abs(dy)), res + 1e-9) << "pose " << k;
    EXPECT_GT(std::hypot(dx, dy), 0.0) << "pose " << k;
    // Each pose lies on the smoothed polyline.
    double nearest = 1e9;
    for (std::size_t s = 1; s < r.waypoints.size(); ++s) {
      const Point2 a = r.waypoints[s - 1], b = r.waypoints[s];
      const double len2 = (b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y);
      double t =
          len2 > 0
              ? ((r.poses[k].x - a.x) * (b.x - a.x) + (r.poses[k].y - a.y) * (b.y - a.y)) / len2
              : 0;
      t = std::clamp(t, 0.0, 1.0);
      nearest = std::min(nearest, std::hypot(a.x + t * (b.x - a.x) - r.poses[k].x,
                                             a.y + t * (b.y - a.y) - r.poses[k].y));
    }
    EXPECT_LT(nearest, 1e-9) << "pose " << k << " is off the smoothed path";
  }
  EXPECT_DOUBLE_EQ(r.poses.back().yaw, 0.4);
  EXPECT_NEAR(r.poses.back().x, 3.6, 1e-12);
}

TEST(GlobalPlanner, AStarMatchesDijkstraOnAnInflatedRoom) {
  // The default search (A*, radix heap, reopening) against the Dijkstra reference, on costs
  // with inflation bands; the A* searches far fewer cells.
  const LayeredCostmap wide = wallWithGap(0.9, 0.2);
  GlobalPlannerParams dp;
  dp.use_dijkstra = true;
  GlobalPlanner dijkstra(dp), astar;
  ASSERT_FALSE(astar.params().use_dijkstra) << "A* is the default";
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x(0.1, 3.9), y(0.1, 1.9);
  int compared = 0;
  std::size_t expanded_a = 0, expanded_d = 0;
  for (int k = 0; k < 60; ++k) {
    const Pose2D s{x(rng), y(rng), 0.0}, g{x(rng), y(rng), 0.0};
    const PlanResult d = dijkstra.makePlan(wide.costmap(), s, g);
    const PlanResult a = astar.makePlan(wide.costmap(), s, g);
    ASSERT_EQ(a.status, d.status) << k;
    if (!d.found()) continue;
    ++compared;
    EXPECT_NEAR(a.grid_cost, d.grid_cost, 1e-4 * d.grid_cost + 0.5) << k;
    EXPECT_GE(a.grid_cost, d.grid_cost - 1e-3 * d.grid_cost) << k;
    expanded_a += a.expanded_cells;
    expanded_d += d.expanded_cells;
  }
  EXPECT_GT(compared, 20);
  EXPECT_LT(expanded_a, expanded_d);
}
