// move_base's parameters as its users write them: a configuration in the ROS navigation
// tutorial's layout (test/data/user_config/), this package's own (config/move_base_params.yaml,
// plugins layout) and bad values, checked for what was read and what was warned.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "shoring_nav/move_base_config.h"

using namespace shoring_nav;

namespace {
const std::string kData = TEST_DATA_DIR;

// rosparam load FILE [ns]: merges the file's keys into the tree (below ns).
void load(YAML::Node& root, const std::string& file, const std::string& ns = "") {
  const YAML::Node doc = YAML::LoadFile(file);
  YAML::Node target = ns.empty() ? root : root[ns];
  std::function<void(YAML::Node, const YAML::Node&)> merge = [&](YAML::Node to,
                                                                 const YAML::Node& from) {
    for (const auto& kv : from) {
      const std::string key = kv.first.as<std::string>();
      if (kv.second.IsMap() && to[key] && to[key].IsMap()) {
        merge(to[key], kv.second);
      } else {
        to[key] = YAML::Clone(kv.second);
      }
    }
  };
  merge(target, doc);
}

// The tutorial's move_base launch file:
//   <rosparam file="costmap_common_params.yaml" command="load" ns="global_costmap"/>
//   <rosparam file="costmap_common_params.yaml" command="load" ns="local_costmap"/>
//   <rosparam file="local_costmap_params.yaml" command="load"/>  ... and the others.
YAML::Node userConfig() {
  const std::string dir = kData + "/user_config/";
  YAML::Node root(YAML::NodeType::Map);
  load(root, dir + "costmap_common_params.yaml", "global_costmap");
  load(root, dir + "costmap_common_params.yaml", "local_costmap");
  load(root, dir + "local_costmap_params.yaml");
  load(root, dir + "global_costmap_params.yaml");
  load(root, dir + "base_local_planner_params.yaml");
  load(root, dir + "move_base_params.yaml");
  return root;
}

bool warned(const std::vector<std::string>& warnings, const std::string& key) {
  return std::any_of(warnings.begin(), warnings.end(),
                     [&](const std::string& w) { return w.rfind(key + ": ", 0) == 0; });
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += "\n  " + l;
  return out;
}
}  // namespace

TEST(MoveBaseConfig, ReadsTheTutorialLayout) {
  std::vector<std::string> warnings;
  const MoveBaseConfig c = readMoveBaseConfig(userConfig(), "/move_base/", warnings);

  // move_base's own keys.
  EXPECT_DOUBLE_EQ(c.controller_frequency_hz, 10.0);
  EXPECT_DOUBLE_EQ(c.navigator.controller_period, 0.1);
  EXPECT_DOUBLE_EQ(c.navigator.oscillation_timeout, 10.0);
  EXPECT_DOUBLE_EQ(c.navigator.oscillation_distance, 0.2);
  EXPECT_DOUBLE_EQ(c.navigator.planner_frequency, 0.0);

  // navfn: its parameters under NavfnROS/, its cell cost (50 + 0.8 * cost).
  EXPECT_EQ(c.base_global_planner, "navfn/NavfnROS");
  EXPECT_EQ(c.global_planner_name, "NavfnROS");
  EXPECT_FALSE(c.planner.allow_unknown);
  EXPECT_DOUBLE_EQ(c.planner.default_tolerance_m, 0.2);
  EXPECT_DOUBLE_EQ(c.planner.cost_factor, 0.8);
  EXPECT_DOUBLE_EQ(c.planner.neutral_cost, 50.0);

  // The pre-plugin costmap layout: common keys in each costmap's namespace.
  const CostmapConfig& g = c.global_costmap;
  EXPECT_EQ(g.global_frame, "map");
  EXPECT_FALSE(g.params.rolling_window);
  EXPECT_TRUE(g.params.use_static_layer);
  EXPECT_TRUE(g.params.use_obstacle_layer);
  EXPECT_TRUE(g.params.use_inflation_layer);
  EXPECT_DOUBLE_EQ(g.params.inflation_radius_m, 0.55);
  EXPECT_DOUBLE_EQ(g.params.cost_scaling_factor, 5.0);
  EXPECT_DOUBLE_EQ(g.params.obstacle_range_m, 2.5);
  EXPECT_DOUBLE_EQ(g.params.raytrace_range_m, 3.0);
  ASSERT_EQ(g.sources.size(), 1u);
  EXPECT_EQ(g.sources[0].name, "laser_scan_sensor");
  EXPECT_EQ(g.sources[0].topic, "scan");
  EXPECT_EQ(g.sources[0].sensor_frame, "laser_link");
  EXPECT_TRUE(g.sources[0].marking);
  EXPECT_TRUE(g.sources[0].clearing);
  EXPECT_TRUE(g.sources[0].inf_is_valid);
  EXPECT_DOUBLE_EQ(g.sources[0].obstacle_range_m, 2.5);
  // The footprint, padded by costmap_2d's default footprint_padding of 0.01 m.
  ASSERT_EQ(g.params.footprint.size(), 4u);
  EXPECT_NEAR(g.params.footprint[0].x, 0.36, 1e-12);
  EXPECT_NEAR(g.params.footprint[0].y, 0.26, 1e-12);
  EXPECT_NEAR(g.params.footprint[2].x, -0.36, 1e-12);

  const CostmapConfig& l = c.local_costmap;
  EXPECT_EQ(l.global_frame, "odom");
  EXPECT_TRUE(l.params.rolling_window);
  EXPECT_FALSE(l.params.use_static_layer);  // static_map: false
  EXPECT_DOUBLE_EQ(l.params.width_m, 6.0);
  EXPECT_DOUBLE_EQ(l.params.height_m, 6.0);
  EXPECT_DOUBLE_EQ(l.params.resolution_m, 0.05);
  EXPECT_DOUBLE_EQ(l.publish_frequency_hz, 2.0);
  EXPECT_DOUBLE_EQ(l.params.inflation_radius_m, 0.55);
  ASSERT_EQ(l.sources.size(), 1u);
  EXPECT_EQ(l.sources[0].topic, "scan");

  // DWAPlannerROS.
  EXPECT_DOUBLE_EQ(c.controller.max_vel_x, 0.45);
  EXPECT_DOUBLE_EQ(c.controller.max_vel_theta, 1.2);
  EXPECT_DOUBLE_EQ(c.controller.min_vel_theta, 0.3);
  EXPECT_DOUBLE_EQ(c.controller.acc_lim_x, 2.0);
  EXPECT_DOUBLE_EQ(c.controller.sim_time, 1.5);
  EXPECT_EQ(c.controller.vx_samples, 8);
  EXPECT_DOUBLE_EQ(c.controller.goal_distance_bias, 20.0);
  EXPECT_DOUBLE_EQ(c.controller.occdist_scale, 0.02);
  EXPECT_DOUBLE_EQ(c.controller.xy_goal_tolerance, 0.15);
  EXPECT_DOUBLE_EQ(c.controller.sim_period, 0.1);

  // Exactly the keys this package does not support, each named.
  const std::vector<std::string> expected = {
      "/move_base/NavfnROS/visualize_potential",
      "/move_base/DWAPlannerROS/max_vel_trans",
      "/move_base/global_costmap/max_obstacle_height",
      "/move_base/global_costmap/update_frequency",
      "/move_base/local_costmap/max_obstacle_height",
      "/move_base/local_costmap/update_frequency",
      "/move_base/shutdown_costmaps",
  };
  for (const std::string& key : expected)
    EXPECT_TRUE(warned(warnings, key)) << key << joined(warnings);
  EXPECT_EQ(warnings.size(), expected.size()) << joined(warnings);
  // y velocities of 0 fit a differential drive: no warning.
  EXPECT_FALSE(warned(warnings, "/move_base/DWAPlannerROS/max_vel_y"));
}

TEST(MoveBaseConfig, OwnConfigurationIsReadWithoutAWarning) {
  YAML::Node root(YAML::NodeType::Map);
  load(root, kData + "/../../config/move_base_params.yaml");
  std::vector<std::string> warnings;
  const MoveBaseConfig c = readMoveBaseConfig(root, "/move_base/", warnings);
  EXPECT_TRUE(warnings.empty()) << joined(warnings);
  EXPECT_EQ(c.global_planner_name, "GlobalPlanner");
  EXPECT_FALSE(c.planner.use_dijkstra);
  EXPECT_DOUBLE_EQ(c.planner.cost_factor, 3.0);
  EXPECT_EQ(c.global_costmap.global_frame, "map");
  EXPECT_EQ(c.local_costmap.global_frame, "odom");
  EXPECT_TRUE(c.global_costmap.params.use_static_layer);
  EXPECT_FALSE(c.global_costmap.params.track_unknown_space);
  EXPECT_FALSE(c.local_costmap.params.use_static_layer);
  EXPECT_TRUE(c.local_costmap.params.use_obstacle_layer);
  EXPECT_DOUBLE_EQ(c.local_costmap.params.width_m, 3.0);
  ASSERT_EQ(c.local_costmap.sources.size(), 1u);
  EXPECT_TRUE(c.local_costmap.sources[0].clearing);
  // The Forbot footprint without padding (footprint_padding: 0).
  EXPECT_NEAR(c.global_costmap.params.footprint[0].x, 0.35, 1e-12);
  EXPECT_DOUBLE_EQ(c.navigator.planner_frequency, 1.0);
  EXPECT_DOUBLE_EQ(c.controller.oscillation_reset_angle, 0.8);
}

TEST(MoveBaseConfig, PluginsLayoutWarnsAboutPrePluginKeysAndUnknownLayers) {
  YAML::Node root = YAML::Load(R"(
global_costmap:
  inflation_radius: 0.9
  plugins:
    - {name: static, type: "costmap_2d::StaticLayer"}
    - {name: sonar, type: "range_sensor_layer::RangeSensorLayer"}
    - {name: inflation, type: "costmap_2d::InflationLayer"}
  inflation: {inflation_radius: 0.4, cost_scaling_factor: 3.0}
  sonar: {topics: [sonar]}
GlobalPlanner: {use_quadratic: true}
my_typo_key: 1
)");
  std::vector<std::string> warnings;
  const MoveBaseConfig c = readMoveBaseConfig(root, "/mb/", warnings);
  EXPECT_TRUE(c.global_costmap.params.use_static_layer);
  EXPECT_FALSE(c.global_costmap.params.use_obstacle_layer);
  EXPECT_DOUBLE_EQ(c.global_costmap.params.inflation_radius_m, 0.4);
  EXPECT_DOUBLE_EQ(c.global_costmap.params.cost_scaling_factor, 3.0);
  EXPECT_TRUE(warned(warnings, "/mb/global_costmap/inflation_radius")) << joined(warnings);
  EXPECT_TRUE(warned(warnings, "/mb/global_costmap/plugins[1]")) << joined(warnings);
  EXPECT_TRUE(warned(warnings, "/mb/GlobalPlanner/use_quadratic")) << joined(warnings);
  EXPECT_TRUE(warned(warnings, "/mb/my_typo_key")) << joined(warnings);
  EXPECT_EQ(warnings.size(), 4u) << joined(warnings);
}

TEST(MoveBaseConfig, PlannerParametersOfAnUnusedPlannerAreWarnedAbout) {
  YAML::Node root = YAML::Load(R"(
GlobalPlanner: {cost_factor: 0.55}
NavfnROS: {allow_unknown: false}
)");
  std::vector<std::string> warnings;
  const MoveBaseConfig c = readMoveBaseConfig(root, "/move_base/", warnings);
  EXPECT_EQ(c.base_global_planner, "global_planner/GlobalPlanner");
  EXPECT_DOUBLE_EQ(c.planner.cost_factor, 0.55);
  EXPECT_TRUE(c.planner.allow_unknown);
  EXPECT_TRUE(warned(warnings, "/move_base/NavfnROS")) << joined(warnings);
  EXPECT_EQ(warnings.size(), 1u) << joined(warnings);
}

TEST(MoveBaseConfig, BadValuesNameTheirKey) {
  auto error = [](const std::string& yaml) -> std::string {
    std::vector<std::string> warnings;
    try {
      readMoveBaseConfig(YAML::Load(yaml), "/move_base/", warnings);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(error("global_costmap: {inflation_radius: .nan}")
                .find("/move_base/global_costmap/inflation_radius: expected a finite number"),
            std::string::npos);
  EXPECT_NE(error("local_costmap: {width: -3}").find("/move_base/local_costmap/width"),
            std::string::npos);
  EXPECT_NE(error("controller_frequency: fast")
                .find("/move_base/controller_frequency: expected a "
                      "number, got 'fast'"),
            std::string::npos);
  EXPECT_NE(error("DWAPlannerROS: {vx_samples: 2.5}").find("/move_base/DWAPlannerROS/vx_samples"),
            std::string::npos);
  EXPECT_NE(error("recovery_behavior_enabled: maybe").find("expected true or false"),
            std::string::npos);
  EXPECT_NE(
      error("base_global_planner: carrot_planner/CarrotPlanner")
          .find("/move_base/base_global_planner: 'carrot_planner/CarrotPlanner' is not built"),
      std::string::npos);
  EXPECT_NE(error("base_local_planner: teb_local_planner/TebLocalPlannerROS")
                .find("/move_base/base_local_planner"),
            std::string::npos);
  EXPECT_NE(
      error("footprint: [[0.3, 0.2], [0.3, -0.2], [0.3]]").find("/move_base/footprint: point 2"),
      std::string::npos)
      << "the footprint is searched from the costmap's namespace up";
  EXPECT_NE(error("footprint: [[1, 1], [1, -1]]").find("at least 3"), std::string::npos);
  EXPECT_NE(error("backout_distance_m: .nan").find("/move_base/backout_distance_m"),
            std::string::npos);
  EXPECT_NE(error("backout_distance_m: -0.3").find("/move_base/backout_distance_m"),
            std::string::npos);
  EXPECT_NE(error("backout_speed_mps: 0").find("/move_base/backout_speed_mps"), std::string::npos);
  EXPECT_NE(error("backout_check_distance_m: .inf").find("/move_base/backout_check_distance_m"),
            std::string::npos);
}

TEST(MoveBaseConfig, BackOutRecoveryIsOffUnlessAskedFor) {
  std::vector<std::string> warnings;
  const MoveBaseConfig off = readMoveBaseConfig(YAML::Load("{}"), "/move_base/", warnings);
  EXPECT_EQ(off.navigator.backout_distance_m, 0.0);
  const MoveBaseConfig on = readMoveBaseConfig(
      YAML::Load("{backout_distance_m: 0.4, backout_speed_mps: 0.08, backout_check_distance_m: "
                 "0.15}"),
      "/move_base/", warnings);
  EXPECT_TRUE(warnings.empty()) << joined(warnings);
  EXPECT_DOUBLE_EQ(on.navigator.backout_distance_m, 0.4);
  EXPECT_DOUBLE_EQ(on.navigator.backout_speed_mps, 0.08);
  EXPECT_DOUBLE_EQ(on.navigator.backout_check_distance_m, 0.15);
}

TEST(MoveBaseConfig, FootprintInTheCostmapWinsOverTheOneAbove) {
  YAML::Node root = YAML::Load(R"(
robot_radius: 0.3
footprint_padding: 0.0
local_costmap: {robot_radius: 0.2}
)");
  std::vector<std::string> warnings;
  const MoveBaseConfig c = readMoveBaseConfig(root, "/move_base/", warnings);
  EXPECT_TRUE(warnings.empty()) << joined(warnings);
  EXPECT_NEAR(circumscribedRadius(c.global_costmap.params.footprint), 0.3, 1e-9);
  EXPECT_NEAR(circumscribedRadius(c.local_costmap.params.footprint), 0.2, 1e-9);
}

TEST(MoveBaseConfig, TopLevelGlobalFrameSetsBothCostmapsUnlessTheLocalHasItsOwn) {
  std::vector<std::string> warnings;
  MoveBaseConfig c = readMoveBaseConfig(YAML::Load("global_frame: world"), "/mb/", warnings);
  EXPECT_EQ(c.global_costmap.global_frame, "world");
  EXPECT_EQ(c.local_costmap.global_frame, "world");
  EXPECT_TRUE(c.local_costmap.params.use_static_layer) << "same frame: the map is drawn";
  c = readMoveBaseConfig(YAML::Load("global_frame: world\nlocal_costmap: {global_frame: odom}"),
                         "/mb/", warnings);
  EXPECT_EQ(c.global_costmap.global_frame, "world");
  EXPECT_EQ(c.local_costmap.global_frame, "odom");
  EXPECT_FALSE(c.local_costmap.params.use_static_layer);
  EXPECT_TRUE(warned(warnings, "/mb/local_costmap")) << joined(warnings);
}

TEST(MoveBaseConfig, WarnsWhenTheFinalApproachEndsBeforeTheStraightRunsStart) {
  std::vector<std::string> warnings;
  readMoveBaseConfig(YAML::Load("{goal_approach_distance: 0.5, DWAPlannerROS: "
                                "{final_approach_distance: 0.5}}"),
                     "/move_base/", warnings);
  EXPECT_TRUE(warned(warnings, "/move_base/DWAPlannerROS/final_approach_distance"))
      << joined(warnings);
  readMoveBaseConfig(YAML::Load("{goal_approach_distance: 0.5, DWAPlannerROS: "
                                "{final_approach_distance: 0.7}}"),
                     "/move_base/", warnings);
  EXPECT_TRUE(warnings.empty()) << joined(warnings);
}
