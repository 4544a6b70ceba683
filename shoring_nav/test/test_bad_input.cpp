// Bad input to the map loader and the costmap: every number finite and in range, sizes checked
// against what they imply before anything is allocated, unknown and duplicate keys named.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "shoring_nav/costmap.h"
#include "shoring_nav/map.h"
#include "test_util.h"

using shoring_nav::MapError;
using shoring_nav_test::TempDir;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::string kYaml =
    "image: m.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
    "occupied_thresh: 0.65\nfree_thresh: 0.196\n";

std::string mapError(const std::string& path) {
  try {
    shoring_nav::loadMap(path);
  } catch (const MapError& e) {
    return e.what();
  }
  return "accepted";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  return text.replace(text.find(from), from.size(), to);
}

TEST(MapBadInput, DescriptionsAreCheckedKeyByKey) {
  TempDir dir;
  dir.write("m.pgm", std::string("P5\n4 2\n255\n") + std::string(8, '\xff'));
  EXPECT_EQ(mapError(dir.write("ok.yaml", kYaml)), "accepted");
  struct Case {
    const char* what;
    std::string yaml;
    std::string fragment;
  };
  const std::vector<Case> cases = {
      {"resolution 1e-300", replaced(kYaml, "0.05", "1e-300"), "'resolution': is 1e-300"},
      {"resolution NaN", replaced(kYaml, "0.05", ".nan"), "'resolution': is nan"},
      {"resolution infinite", replaced(kYaml, "0.05", ".inf"), "'resolution': is inf"},
      {"origin NaN", replaced(kYaml, "[0.0, 0.0, 0.0]", "[.nan, 0.0, 0.0]"), "'origin': x is nan"},
      {"origin 1e300", replaced(kYaml, "[0.0, 0.0, 0.0]", "[0.0, 1e300, 0.0]"), "'origin': y is"},
      {"yaw infinite", replaced(kYaml, "[0.0, 0.0, 0.0]", "[0.0, 0.0, .inf]"), "'origin': yaw"},
      {"typo", replaced(kYaml, "resolution:", "resolutoin:"), "'resolutoin': unknown (line 2"},
      {"duplicate", kYaml + "resolution: 0.1\n", "'resolution': given twice (lines 2 and 7)"},
      {"a list as the image", replaced(kYaml, "m.pgm", "[a, b]"), "'image'"},
  };
  for (const auto& c : cases) {
    const std::string message = mapError(dir.write("bad.yaml", c.yaml));
    EXPECT_NE(message.find(c.fragment), std::string::npos)
        << c.what << ": expected '" << c.fragment << "' in: " << message;
    EXPECT_NE(message.find("bad.yaml"), std::string::npos) << message;
  }
  EXPECT_NE(mapError(dir.path()).find("is not a regular file"), std::string::npos);
  EXPECT_NE(mapError(dir.write("big.yaml", std::string(2 << 20, '#'))).find("bytes, more than"),
            std::string::npos);
}

TEST(MapBadInput, PgmHeadersAreCheckedBeforeAllocating) {
  TempDir dir;
  // 50000 x 50000 pixels claimed, 1 kB given: refused by the cell limit before any allocation.
  dir.write("huge.pgm", "P5\n50000 50000\n255\n" + std::string(1000, '\0'));
  EXPECT_NE(mapError(dir.write("huge.yaml", replaced(kYaml, "m.pgm", "huge.pgm")))
                .find("claims 50000 x 50000 = 2500000000 pixels, more than the limit"),
            std::string::npos);
  // Within the limit, but the file is too short for its header.
  dir.write("short.pgm", "P5\n4000 4000\n255\n" + std::string(1000, '\0'));
  EXPECT_NE(mapError(dir.write("short.yaml", replaced(kYaml, "m.pgm", "short.pgm")))
                .find("the header claims 4000 x 4000 pixels (16000000 bytes at least), the file "
                      "holds 1000 bytes"),
            std::string::npos);
  dir.write("short2.pgm", "P2\n1000 1000\n255\n0 0 0\n");
  EXPECT_NE(mapError(dir.write("short2.yaml", replaced(kYaml, "m.pgm", "short2.pgm")))
                .find("truncated P2 PGM"),
            std::string::npos);
  std::string message = mapError(dir.write("dir.yaml", replaced(kYaml, "m.pgm", ".")));
  EXPECT_NE(message.find("not a regular file"), std::string::npos) << message;
}

TEST(MapBadInput, GridsFromElsewhereAndResamplingAreBounded) {
  shoring_nav::OccupancyMap map = shoring_nav_test::makeMap(100, 50, 0.05);
  EXPECT_NO_THROW(shoring_nav::checkMap(map));
  auto error = [](const shoring_nav::OccupancyMap& m) {
    try {
      shoring_nav::checkMap(m);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  shoring_nav::OccupancyMap bad = map;
  bad.data.pop_back();
  EXPECT_NE(error(bad).find("has 4999 values"), std::string::npos);
  bad = map;
  bad.resolution_m = kNaN;
  EXPECT_NE(error(bad).find("resolution nan"), std::string::npos);
  bad = map;
  bad.origin_x_m = kNaN;
  EXPECT_NE(error(bad).find("origin"), std::string::npos);
  bad = map;
  bad.width = 100000;
  bad.height = 100000;
  EXPECT_NE(error(bad).find("100000 x 100000"), std::string::npos);
  EXPECT_THROW(shoring_nav::resampleMap(map, 1e-5), std::invalid_argument);
  EXPECT_THROW(shoring_nav::resampleMap(map, kNaN), std::invalid_argument);
  try {
    shoring_nav::resampleMap(shoring_nav_test::makeMap(4000, 4000, 0.05), 0.005);
    ADD_FAILURE() << "a 40000 x 40000 grid was made";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("more than the limit"), std::string::npos) << e.what();
  }
  EXPECT_EQ(shoring_nav::resampleMap(map, 0.1).width, 50u);
}

TEST(CostmapBadInput, EveryParameterIsFiniteAndInRange) {
  auto error = [](const shoring_nav::CostmapParams& p) {
    try {
      shoring_nav::LayeredCostmap costmap(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const shoring_nav::CostmapParams good;
  EXPECT_EQ(error(good), "accepted");
  struct Case {
    const char* what;
    std::function<void(shoring_nav::CostmapParams&)> change;
    std::string fragment;
  };
  const std::vector<Case> cases = {
      {"NaN inflation", [](auto& p) { p.inflation_radius_m = kNaN; }, "inflation_radius_m is nan"},
      {"inflation 1e4", [](auto& p) { p.inflation_radius_m = 1e4; }, "inflation_radius_m is 10000"},
      {"inflation of 2000 cells", [](auto& p) { p.inflation_radius_m = 100; }, "more than 1000"},
      {"negative inflation", [](auto& p) { p.inflation_radius_m = -1; }, "inflation_radius_m"},
      {"NaN cost scaling", [](auto& p) { p.cost_scaling_factor = kNaN; }, "cost_scaling_factor"},
      {"negative cost scaling", [](auto& p) { p.cost_scaling_factor = -3; },
       "cost_scaling_factor is -3"},
      {"resolution 1e-300", [](auto& p) { p.resolution_m = 1e-300; }, "resolution_m is 1e-300"},
      {"footprint 1e6 m", [](auto& p) { p.footprint = shoring_nav::circleFootprint(1e6); },
       "footprint point 0"},
      {"NaN footprint", [](auto& p) { p.footprint[1].x = kNaN; }, "footprint point 1 (nan"},
      {"two-point footprint", [](auto& p) { p.footprint.resize(2); }, "footprint has 2 points"},
      {"huge rolling window",
       [](auto& p) {
         p.rolling_window = true;
         p.width_m = p.height_m = 5000;
       },
       "rolling window"},
      {"NaN obstacle range", [](auto& p) { p.obstacle_range_m = kNaN; }, "obstacle_range_m"},
      {"lethal threshold 0", [](auto& p) { p.lethal_threshold = 0; }, "lethal_threshold"},
  };
  for (const auto& c : cases) {
    shoring_nav::CostmapParams p = good;
    c.change(p);
    const std::string message = error(p);
    EXPECT_NE(message.find(c.fragment), std::string::npos)
        << c.what << ": expected '" << c.fragment << "' in: " << message;
  }
}

}  // namespace
