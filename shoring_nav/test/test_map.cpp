#include <gtest/gtest.h>

#include <string>

#include "shoring_nav/map.h"
#include "test_util.h"

using shoring_nav::MapError;
using shoring_nav::OccupancyMap;
using shoring_nav_test::TempDir;

namespace {

// One row of five pixels: 0 (black), 50, 128, 200, 255 (white), above a row of 255s.
std::string pgm5() {
  std::string s = "P5\n# a comment\n5 2\n255\n";
  for (int v : {0, 50, 128, 200, 255}) s.push_back(static_cast<char>(v));
  for (int k = 0; k < 5; ++k) s.push_back(static_cast<char>(255));
  return s;
}

std::string yaml(const std::string& image, const std::string& extra = "") {
  return "image: " + image +
         "\nresolution: 0.05\norigin: [1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
         "free_thresh: 0.196\n" +
         extra;
}

std::vector<int> topRow(const OccupancyMap& map) {
  std::vector<int> row;
  for (unsigned x = 0; x < map.width; ++x) row.push_back(map.at(x, map.height - 1));
  return row;
}

}  // namespace

TEST(MapLoading, TrinaryModeAppliesThresholdsAndFlipsRows) {
  TempDir dir;
  dir.write("m.pgm", pgm5());
  const OccupancyMap map = shoring_nav::loadMap(dir.write("m.yaml", yaml("m.pgm")));
  EXPECT_EQ(map.width, 5u);
  EXPECT_EQ(map.height, 2u);
  EXPECT_DOUBLE_EQ(map.resolution_m, 0.05);
  EXPECT_DOUBLE_EQ(map.origin_x_m, 1.0);
  EXPECT_DOUBLE_EQ(map.origin_y_m, -2.0);
  // occ = (255 - p) / 255: 1.0, 0.80, 0.50, 0.22, 0.0 against 0.65 / 0.196.
  EXPECT_EQ(topRow(map), (std::vector<int>{100, 100, -1, -1, 0}));
  for (unsigned x = 0; x < 5; ++x) EXPECT_EQ(map.at(x, 0), 0) << "image bottom row is grid row 0";
}

TEST(MapLoading, ScaleModeInterpolatesBetweenThresholds) {
  TempDir dir;
  dir.write("m.pgm", pgm5());
  const OccupancyMap map =
      shoring_nav::loadMap(dir.write("m.yaml", yaml("m.pgm", "mode: scale\n")));
  // 128: 1 + 98 * (0.498 - 0.196) / 0.454 = 66.2; 200: 1 + 98 * 0.0196 / 0.454 = 5.2.
  EXPECT_EQ(topRow(map), (std::vector<int>{100, 100, 66, 5, 0}));
}

TEST(MapLoading, RawModeKeepsPixelValues) {
  TempDir dir;
  dir.write("m.pgm", pgm5());
  const OccupancyMap map = shoring_nav::loadMap(dir.write("m.yaml", yaml("m.pgm", "mode: raw\n")));
  EXPECT_EQ(topRow(map), (std::vector<int>{0, 50, -128, -56, -1}));  // int8 of 0 50 128 200 255
}

TEST(MapLoading, NegateSwapsBlackAndWhite) {
  TempDir dir;
  dir.write("m.pgm", pgm5());
  std::string text = yaml("m.pgm");
  text.replace(text.find("negate: 0"), 9, "negate: 1");
  const OccupancyMap map = shoring_nav::loadMap(dir.write("m.yaml", text));
  EXPECT_EQ(topRow(map), (std::vector<int>{0, -1, -1, 100, 100}));
}

TEST(MapLoading, AsciiP2And16BitReadLikeP5) {
  TempDir dir;
  dir.write("a.pgm", "P2\n5 2\n255\n0 50 128 200 255\n255 255 255 255 255\n");
  std::string wide = "P5 5 2 65535\n";
  for (int v : {0, 50, 128, 200, 255, 255, 255, 255, 255, 255}) {
    const int w = v * 257;
    wide.push_back(static_cast<char>(w >> 8));
    wide.push_back(static_cast<char>(w & 0xff));
  }
  dir.write("w.pgm", wide);
  dir.write("m.pgm", pgm5());
  const OccupancyMap p5 = shoring_nav::loadMap(dir.write("m.yaml", yaml("m.pgm")));
  const OccupancyMap p2 = shoring_nav::loadMap(dir.write("a.yaml", yaml("a.pgm", "mode: scale\n")));
  const OccupancyMap w16 = shoring_nav::loadMap(dir.write("w.yaml", yaml("w.pgm")));
  EXPECT_EQ(topRow(p2), (std::vector<int>{100, 100, 66, 5, 0}));
  EXPECT_EQ(w16.data, p5.data);
}

TEST(MapLoading, WillowReferenceMap) {
  const OccupancyMap map = shoring_nav::loadMap(std::string(TEST_DATA_DIR) + "/willow-full.yaml");
  EXPECT_EQ(map.width, 540u);
  EXPECT_EQ(map.height, 587u);
  EXPECT_DOUBLE_EQ(map.resolution_m, 0.1);
  std::size_t occupied = 0, free = 0;
  for (int8_t v : map.data) {
    ASSERT_TRUE(v == 0 || v == 100 || v == -1) << int(v);
    occupied += v == 100;
    free += v == 0;
  }
  EXPECT_GT(occupied, 5000u);
  EXPECT_GT(free, 250000u);
}

TEST(MapLoading, ResampleDoublesResolution) {
  OccupancyMap map = shoring_nav_test::makeMap(3, 2, 0.1);
  map.data[1] = 100;  // cell (1, 0)
  const OccupancyMap fine = shoring_nav::resampleMap(map, 0.05);
  EXPECT_EQ(fine.width, 6u);
  EXPECT_EQ(fine.height, 4u);
  EXPECT_EQ(fine.at(2, 0), 100);
  EXPECT_EQ(fine.at(3, 1), 100);
  EXPECT_EQ(fine.at(4, 0), 0);
  EXPECT_EQ(fine.at(2, 2), 0);
}

namespace {
// Expects loading to fail with a message that names the file and (if given) the key.
void expectError(const std::string& yaml_file, const std::string& named_file,
                 const std::string& key, const std::string& problem_part) {
  try {
    shoring_nav::loadMap(yaml_file);
    FAIL() << "no error for " << yaml_file;
  } catch (const MapError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(named_file), std::string::npos) << what;
    EXPECT_EQ(e.key(), key) << what;
    if (!key.empty()) {
      EXPECT_NE(what.find("'" + key + "'"), std::string::npos) << what;
    }
    EXPECT_NE(what.find(problem_part), std::string::npos) << what;
  }
}
}  // namespace

TEST(MapLoadingErrors, YamlKeysAreNamed) {
  TempDir dir;
  dir.write("m.pgm", pgm5());
  const std::string full = yaml("m.pgm");
  auto without = [&](const std::string& key) {
    std::string t = full;
    const auto at = t.find(key + ":");
    t.erase(at, t.find('\n', at) - at + 1);
    return t;
  };
  for (const std::string key :
       {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"}) {
    expectError(dir.write("no_" + key + ".yaml", without(key)), "no_" + key + ".yaml", key,
                "missing");
  }
  expectError(dir.write("mode.yaml", yaml("m.pgm", "mode: fancy\n")), "mode.yaml", "mode",
              "'fancy'");
  std::string t = full;
  t.replace(t.find("0.05"), 4, "-0.1");
  expectError(dir.write("res.yaml", t), "res.yaml", "resolution", "positive");
  t = full;
  t.replace(t.find("[1.0, -2.0, 0.0]"), 16, "[1.0, 2.0]");
  expectError(dir.write("origin.yaml", t), "origin.yaml", "origin", "[x, y, yaw]");
  t = full;
  t.replace(t.find("0.65"), 4, "1.5");
  expectError(dir.write("occ.yaml", t), "occ.yaml", "occupied_thresh", "[0, 1]");
  t = full;
  t.replace(t.find("0.196"), 5, "abc");
  expectError(dir.write("free.yaml", t), "free.yaml", "free_thresh", "not a number");
}

TEST(MapLoadingErrors, BadFilesAreNamed) {
  TempDir dir;
  expectError(dir.path() + "/absent.yaml", "absent.yaml", "", "cannot open");
  expectError(dir.write("syntax.yaml", "image: [unclosed\n"), "syntax.yaml", "", "YAML");
  expectError(dir.write("noimg.yaml", yaml("missing.pgm")), "missing.pgm", "", "cannot open");
  dir.write("png.pgm", "\x89PNG\r\n\x1a\n");
  expectError(dir.write("png.yaml", yaml("png.pgm")), "png.pgm", "", "not a PGM");
  dir.write("short.pgm", "P5\n5 2\n255\nabc");
  expectError(dir.write("short.yaml", yaml("short.pgm")), "short.pgm", "", "truncated");
  dir.write("header.pgm", "P5\n5 x\n255\n");
  expectError(dir.write("header.yaml", yaml("header.pgm")), "header.pgm", "", "height");
  dir.write("p2.pgm", "P2\n2 2\n255\n0 1 2\n");
  expectError(dir.write("p2.yaml", yaml("p2.pgm")), "p2.pgm", "", "P2");
}
