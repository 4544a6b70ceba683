#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "shoring_nav/costmap.h"
#include "test_util.h"

using namespace shoring_nav;
using shoring_nav_test::fillRect;
using shoring_nav_test::makeMap;

namespace {
CostmapParams staticParams(double inscribed = 0.2, double inflation = 0.5, double csf = 10.0) {
  CostmapParams p;
  p.footprint = {{inscribed, inscribed},
                 {-inscribed, inscribed},
                 {-inscribed, -inscribed},
                 {inscribed, -inscribed}};
  p.inflation_radius_m = inflation;
  p.cost_scaling_factor = csf;
  p.resolution_m = 0.05;
  return p;
}
}  // namespace

TEST(Footprint, ParseAndRadii) {
  const Polygon fp = parseFootprint("[[0.4, 0.3], [-0.4, 0.3], [-0.4, -0.3], [0.4, -0.3]]");
  ASSERT_EQ(fp.size(), 4u);
  EXPECT_DOUBLE_EQ(fp[1].x, -0.4);
  EXPECT_NEAR(inscribedRadius(fp), 0.3, 1e-12);
  EXPECT_NEAR(circumscribedRadius(fp), 0.5, 1e-12);
  EXPECT_THROW(parseFootprint("[[0.4, 0.3], [-0.4, 0.3]]"), std::invalid_argument);
  EXPECT_THROW(parseFootprint("[[0.4, 0.3], [-0.4, x], [1, 1]]"), std::invalid_argument);
  EXPECT_THROW(parseFootprint("0.4, 0.3"), std::invalid_argument);
  EXPECT_TRUE(pointInPolygon(fp, {0.39, 0.29}));
  EXPECT_FALSE(pointInPolygon(fp, {0.41, 0.0}));
}

TEST(Inflation, FormulaAtExactDistances) {
  EXPECT_EQ(inflatedCost(0.0, 0.3, 0.55, 10.0), costs::kLethal);
  EXPECT_EQ(inflatedCost(0.05, 0.3, 0.55, 10.0), costs::kInscribed);
  EXPECT_EQ(inflatedCost(0.3, 0.3, 0.55, 10.0), costs::kInscribed);
  // 252 * exp(-10 * 0.1) = 92.7, truncated as costmap_2d casts to unsigned char.
  EXPECT_EQ(inflatedCost(0.4, 0.3, 0.55, 10.0), 92);
  EXPECT_EQ(inflatedCost(0.55, 0.3, 0.55, 10.0), static_cast<uint8_t>(252 * std::exp(-2.5)));
  EXPECT_EQ(inflatedCost(0.56, 0.3, 0.55, 10.0), costs::kFree);
}

TEST(Inflation, CellsAroundOneObstacle) {
  OccupancyMap map = makeMap(41, 41, 0.05);
  fillRect(map, 20, 20, 21, 21);
  LayeredCostmap costmap(staticParams(0.2, 0.5, 10.0));
  costmap.setStaticMap(map);
  costmap.update();
  const Costmap2D& c = costmap.costmap();
  EXPECT_EQ(c.cost(20, 20), costs::kLethal);
  EXPECT_EQ(c.cost(24, 20), costs::kInscribed);  // 0.20 m = inscribed radius
  EXPECT_EQ(c.cost(25, 20), static_cast<uint8_t>(252 * std::exp(-10 * 0.05)));
  EXPECT_EQ(c.cost(23, 24), static_cast<uint8_t>(252 * std::exp(-10 * (0.25 - 0.2))));  // 3-4-5
  EXPECT_EQ(c.cost(26, 28), static_cast<uint8_t>(252 * std::exp(-10 * (0.5 - 0.2))));   // 6-8-10
  EXPECT_EQ(c.cost(30, 20), static_cast<uint8_t>(252 * std::exp(-10 * 0.3)));           // 0.5 m
  EXPECT_EQ(c.cost(31, 20), costs::kFree);
  EXPECT_EQ(c.cost(27, 28), costs::kFree);  // sqrt(49 + 64) * 0.05 = 0.53 m
}

TEST(Inflation, MatchesBruteForceNearestObstacle) {
  std::mt19937 rng(7);
  OccupancyMap map = makeMap(60, 50, 0.05);
  std::uniform_int_distribution<int> x(0, 59), y(0, 49), len(1, 8);
  for (int k = 0; k < 25; ++k) {
    const int x0 = x(rng), y0 = y(rng);
    fillRect(map, x0, y0, std::min(60, x0 + len(rng)), std::min(50, y0 + len(rng)));
  }
  const CostmapParams params = staticParams(0.17, 0.6, 4.0);
  LayeredCostmap costmap(params);
  costmap.setStaticMap(map);
  costmap.update();
  const double inscribed = inscribedRadius(params.footprint);
  for (unsigned cy = 0; cy < 50; ++cy) {
    for (unsigned cx = 0; cx < 60; ++cx) {
      double best = std::numeric_limits<double>::max();
      for (unsigned oy = 0; oy < 50; ++oy)
        for (unsigned ox = 0; ox < 60; ++ox)
          if (map.at(ox, oy) == 100)
            best = std::min(best, std::hypot(double(ox) - cx, double(oy) - cy));
      ASSERT_EQ(costmap.costmap().cost(cx, cy), inflatedCost(best * 0.05, inscribed, 0.6, 4.0))
          << cx << "," << cy;
    }
  }
}

TEST(Inflation, UnknownStaysUnknownUnlessInscribed) {
  OccupancyMap map = makeMap(20, 20, 0.05);
  fillRect(map, 0, 0, 20, 20, -1);
  fillRect(map, 10, 10, 11, 11, 100);
  CostmapParams params = staticParams(0.1, 0.5, 10.0);
  params.track_unknown_space = true;
  LayeredCostmap costmap(params);
  costmap.setStaticMap(map);
  costmap.update();
  EXPECT_EQ(costmap.costmap().cost(12, 10), costs::kInscribed);
  EXPECT_EQ(costmap.costmap().cost(14, 10), costs::kNoInformation);
  params.track_unknown_space = false;
  LayeredCostmap untracked(params);
  untracked.setStaticMap(map);
  untracked.update();
  EXPECT_EQ(untracked.costmap().cost(14, 10), inflatedCost(0.2, 0.1, 0.5, 10.0));
}

namespace {
LaserScan scanFrom(double x, double y, std::vector<float> ranges, double angle_min = 0.0,
                       double increment = 0.0) {
  LaserScan scan;
  scan.sensor_pose = {x, y, 0.0};
  scan.angle_min_rad = angle_min;
  scan.angle_increment_rad = increment;
  scan.range_min_m = 0.05;
  scan.range_max_m = 4.0;
  scan.ranges_m = std::move(ranges);
  return scan;
}
}  // namespace

TEST(ObstacleLayer, MarksClearsAndIgnoresMaxRange) {
  CostmapParams params = staticParams(0.1, 0.1, 10.0);
  params.use_inflation_layer = false;
  params.obstacle_range_m = 2.5;
  params.raytrace_range_m = 3.0;
  LayeredCostmap costmap(params);
  costmap.setStaticMap(makeMap(100, 100, 0.05));  // 5 m x 5 m
  costmap.addScan(scanFrom(0.525, 2.525, {2.0f}));
  costmap.update();
  unsigned mx, my;
  costmap.costmap().worldToMap(2.525, 2.525, mx, my);
  EXPECT_EQ(costmap.costmap().cost(mx, my), costs::kLethal);
  EXPECT_EQ(costmap.costmap().cost(mx - 5, my), costs::kFree);
  // A longer reading along the same ray clears the old hit and marks farther away.
  costmap.addScan(scanFrom(0.525, 2.525, {2.4f}));
  costmap.update();
  EXPECT_EQ(costmap.costmap().cost(mx, my), costs::kFree);
  EXPECT_EQ(costmap.costmap().cost(mx + 8, my), costs::kLethal);
  // Max-range and inf readings clear (up to raytrace_range) and never mark.
  costmap.addScan(scanFrom(0.525, 2.525, {4.0f}));
  costmap.update();
  EXPECT_EQ(costmap.costmap().cost(mx + 8, my), costs::kFree);
  costmap.addScan(scanFrom(0.525, 2.525, {2.4f}));
  costmap.addScan(scanFrom(0.525, 2.525, {std::numeric_limits<float>::infinity()}));
  costmap.update();
  std::size_t lethal = 0;
  for (uint8_t c : costmap.costmap().data()) lethal += c == costs::kLethal;
  EXPECT_EQ(lethal, 0u);
  // Beyond obstacle_range: clears, does not mark.
  costmap.addScan(scanFrom(0.525, 2.525, {2.7f}));
  costmap.update();
  for (uint8_t c : costmap.costmap().data()) lethal += c == costs::kLethal;
  EXPECT_EQ(lethal, 0u);
}

TEST(ObstacleLayer, NeverClearsTheStaticMap) {
  OccupancyMap map = makeMap(100, 100, 0.05);
  fillRect(map, 60, 0, 61, 100);  // wall at x = 3.0 m
  CostmapParams params = staticParams(0.1, 0.1, 10.0);
  params.use_inflation_layer = false;
  LayeredCostmap costmap(params);
  costmap.setStaticMap(map);
  costmap.addScan(scanFrom(0.525, 2.525, {4.0f}));
  costmap.update();
  EXPECT_EQ(costmap.costmap().cost(60, 50), costs::kLethal);
}

TEST(ObstacleLayer, ClearingRecoveryKeepsNearbyObstacles) {
  CostmapParams params = staticParams(0.1, 0.1, 10.0);
  params.use_inflation_layer = false;
  LayeredCostmap costmap(params);
  costmap.setStaticMap(makeMap(100, 100, 0.05));
  const double step = M_PI / 2;
  costmap.addScan(scanFrom(2.525, 2.525, {0.5f, 2.0f}, 0.0, step));  // hits at +x 0.5, +y 2.0
  costmap.update();
  costmap.clearObstaclesOutside(2.525, 2.525, 3.0);
  costmap.update();
  EXPECT_EQ(costmap.costmap().cost(60, 50), costs::kLethal);  // 0.5 m away: kept
  EXPECT_EQ(costmap.costmap().cost(50, 90), costs::kFree);    // 2.0 m away: cleared
}

TEST(KnownObjects, BoxesBlockAndCanBeRemoved) {
  CostmapParams params = staticParams(0.1, 0.3, 10.0);
  LayeredCostmap costmap(params);
  costmap.setStaticMap(makeMap(100, 100, 0.05));
  costmap.setKnownObjects({{"block_1", {2.5, 2.5, M_PI / 4}, 0.4, 0.1}});
  costmap.update();
  unsigned mx, my;
  costmap.costmap().worldToMap(2.5 + 0.12, 2.5 + 0.12, mx, my);  // along the rotated long side
  EXPECT_EQ(costmap.costmap().cost(mx, my), costs::kLethal);
  costmap.costmap().worldToMap(2.5 + 0.12, 2.5 - 0.12, mx, my);  // across it: inflated only
  EXPECT_LT(costmap.costmap().cost(mx, my), costs::kLethal);
  EXPECT_GT(costmap.costmap().cost(mx, my), costs::kFree);
  costmap.setKnownObjects({});
  costmap.update();
  for (uint8_t c : costmap.costmap().data()) ASSERT_EQ(c, costs::kFree);
}

TEST(RollingWindow, FollowsTheRobotAndKeepsObstaclesInPlace) {
  CostmapParams params = staticParams(0.1, 0.1, 10.0);
  params.rolling_window = true;
  params.width_m = 3.0;
  params.height_m = 3.0;
  params.use_inflation_layer = false;
  LayeredCostmap costmap(params);
  OccupancyMap map = makeMap(200, 200, 0.05);
  fillRect(map, 100, 0, 101, 200);  // static wall at x = 5.0 m
  costmap.setStaticMap(map);
  costmap.updateOrigin(4.0, 4.0);
  costmap.addScan(scanFrom(4.025, 4.025, {0.5f}, M_PI / 2, 0.0));  // hit at (4.025, 4.525)
  costmap.update();
  EXPECT_NEAR(costmap.costmap().originX(), 2.5, 1e-9);
  auto costAt = [&](double x, double y) {
    unsigned mx, my;
    EXPECT_TRUE(costmap.costmap().worldToMap(x, y, mx, my)) << x << "," << y;
    return costmap.costmap().cost(mx, my);
  };
  EXPECT_EQ(costAt(5.02, 4.0), costs::kLethal);
  EXPECT_EQ(costAt(4.03, 4.53), costs::kLethal);
  costmap.updateOrigin(4.6, 4.3);
  costmap.update();
  EXPECT_NEAR(costmap.costmap().originX(), 3.1, 1e-9);
  EXPECT_EQ(costAt(5.02, 4.0), costs::kLethal);
  EXPECT_EQ(costAt(4.03, 4.53), costs::kLethal);
  EXPECT_EQ(costAt(4.3, 4.53), costs::kFree);
}

TEST(CostTranslation, OccupancyGridValues) {
  EXPECT_EQ(costToOccupancy(0), 0);
  EXPECT_EQ(costToOccupancy(253), 99);
  EXPECT_EQ(costToOccupancy(254), 100);
  EXPECT_EQ(costToOccupancy(255), -1);
  EXPECT_EQ(costToOccupancy(252), 98);
  EXPECT_EQ(costToOccupancy(1), 1);
}
