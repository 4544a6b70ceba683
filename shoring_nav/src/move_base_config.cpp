#include "shoring_nav/move_base_config.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "shoring_nav/geometry.h"

namespace shoring_nav {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<std::string> splitPath(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream s(path);
  std::string part;
  while (std::getline(s, part, '/'))
    if (!part.empty()) parts.push_back(part);
  return parts;
}

std::string join(const std::string& ns, const std::string& key) {
  return ns.empty() ? key : ns + "/" + key;
}

std::string scalarText(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  std::ostringstream s;
  s << n;
  return s.str();
}
}  // namespace

// --- ParamReader ----------------------------------------------------------------------------

ParamReader::ParamReader(const YAML::Node& root, std::string prefix)
    : root_(root), prefix_(std::move(prefix)) {}

YAML::Node ParamReader::find(const std::string& path) const {
  // Walk by value (yaml-cpp's operator[] on a const node never inserts).
  std::vector<YAML::Node> chain{root_};
  for (const std::string& part : splitPath(path)) {
    const YAML::Node& here = chain.back();
    if (!here.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node next = here[part];
    if (!next.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    chain.push_back(next);
  }
  return chain.back();
}

bool ParamReader::has(const std::string& path) const {
  const YAML::Node n = find(path);
  return n.IsDefined() && !n.IsNull();
}

void ParamReader::markRead(const std::string& path) { read_.insert(path); }

void ParamReader::fail(const std::string& path, const std::string& problem) const {
  throw ConfigError(name(path) + ": " + problem);
}

void ParamReader::warn(const std::string& path, const std::string& problem) {
  warnings.push_back(name(path) + ": " + problem);
}

double ParamReader::number(const std::string& path, double fallback, double min, double max) {
  const YAML::Node n = find(path);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  markRead(path);
  double value = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, value)) {
    fail(path, "expected a number, got '" + scalarText(n) + "'");
  }
  if (!std::isfinite(value) || value < min || value > max) {
    std::ostringstream s;
    s << "expected a finite number in [" << min << ", " << max << "], got " << scalarText(n);
    fail(path, s.str());
  }
  return value;
}

int ParamReader::integer(const std::string& path, int fallback, int min, int max) {
  const double v = number(path, fallback, min, max);
  if (std::floor(v) != v) fail(path, "expected a whole number, got " + scalarText(find(path)));
  return static_cast<int>(v);
}

bool ParamReader::flag(const std::string& path, bool fallback) {
  const YAML::Node n = find(path);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  markRead(path);
  bool value = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, value)) {
    fail(path, "expected true or false, got '" + scalarText(n) + "'");
  }
  return value;
}

std::string ParamReader::text(const std::string& path, const std::string& fallback) {
  const YAML::Node n = find(path);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  markRead(path);
  if (!n.IsScalar()) fail(path, "expected a string");
  return n.Scalar();
}

YAML::Node ParamReader::node(const std::string& path) {
  const YAML::Node n = find(path);
  if (n.IsDefined()) markRead(path);
  return n;
}

bool ParamReader::isRead(const std::string& path) const {
  std::string prefix;
  for (const std::string& part : splitPath(path)) {
    prefix = join(prefix, part);
    if (read_.count(prefix)) return true;
  }
  return false;
}

std::vector<std::string> ParamReader::unread() const {
  std::vector<std::string> out;
  std::vector<std::pair<std::string, YAML::Node>> stack{{"", root_}};
  while (!stack.empty()) {
    const auto [path, n] = stack.back();
    stack.pop_back();
    if (n.IsMap()) {
      std::vector<std::pair<std::string, YAML::Node>> children;
      for (const auto& kv : n) children.push_back({join(path, kv.first.Scalar()), kv.second});
      for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(*it);
    } else if (!path.empty() && !isRead(path)) {
      out.push_back(path);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// --- move_base's layout -------------------------------------------------------------------

namespace {

// Keys that move_base, costmap_2d or the planners define but this package does not build, with
// what happens instead. Any other unread key is reported as unknown.
struct Unsupported {
  const char* key;  // last path component
  const char* why;
};
const Unsupported kUnsupported[] = {
    {"update_frequency", "the costmaps are updated on every scan and every control cycle"},
    {"max_obstacle_height", "the obstacle layer is 2-D (laser scans only)"},
    {"min_obstacle_height", "the obstacle layer is 2-D (laser scans only)"},
    {"origin_z", "the obstacle layer is 2-D"},
    {"z_resolution", "the obstacle layer is 2-D"},
    {"z_voxels", "the obstacle layer is 2-D"},
    {"unknown_threshold", "the obstacle layer is 2-D"},
    {"mark_threshold", "the obstacle layer is 2-D"},
    {"combination_method", "the obstacle layer always overwrites (method 0's maximum)"},
    {"footprint_clearing_enabled", "the footprint does not clear the obstacle layer"},
    {"use_maximum", "the static layer is the lowest layer"},
    {"first_map_only", "every map message replaces the static layer"},
    {"subscribe_to_updates", "map updates are not subscribed (only full maps)"},
    {"unknown_cost_value", "unknown map cells are the map's -1"},
    {"expected_update_rate", "sensor timeouts are not watched"},
    {"observation_persistence", "only the latest scan of each source is used"},
    {"shutdown_costmaps", "the costmaps always run"},
    {"recovery_behaviors", "the recoveries are move_base's default sequence"},
    {"make_plan_clear_costmap", "make_plan does not clear the costmap"},
    {"make_plan_add_unreachable_goal", "make_plan returns no plan to an unreachable goal"},
    {"restore_defaults", "parameters are read once at start-up"},
    {"use_quadratic", "the search is on the 8-connected grid"},
    {"use_grid_path", "the path is the smoothed grid path"},
    {"old_navfn_behavior", "the search is on the 8-connected grid"},
    {"orientation_mode", "poses face along the path, the goal keeps its orientation"},
    {"orientation_window_size", "poses face along the path"},
    {"visualize_potential", "no potential is published"},
    {"publish_potential", "no potential is published"},
    {"outline_map", "cells outside the costmap are never entered"},
    {"planner_window_x", "the planner uses the whole costmap"},
    {"planner_window_y", "the planner uses the whole costmap"},
    {"planner_costmap_publish_frequency", "the global costmap is published by move_base"},
    {"publish_cost_grid", "no cost grid is published"},
    {"publish_traj_pc", "no trajectory cloud is published"},
    {"publish_cost_grid_pc", "no cost grid is published"},
    {"prune_plan", "the local planner follows the plan from its point nearest the robot"},
    {"stop_time_buffer", "trajectories are checked over sim_time"},
    {"scaling_speed", "the footprint is not scaled with speed"},
    {"max_scaling_factor", "the footprint is not scaled with speed"},
    {"trans_stopped_vel", "the robot counts as stopped below min_vel_trans"},
    {"theta_stopped_vel", "the robot counts as stopped below min_vel_theta"},
    {"acc_lim_trans", "acc_lim_x limits the forward acceleration"},
    {"max_vel_trans", "max_vel_x limits the forward speed"},
    {"use_dwa", "the sampling is always the dynamic window"},
    {"controller_frequency", "the local planner runs at move_base's controller_frequency"},
    {"holonomic_robot", "the base is a differential drive"},
};

const char* unsupportedReason(const std::string& path) {
  const std::string key =
      path.substr(path.rfind('/') == std::string::npos ? 0 : path.rfind('/') + 1);
  for (const auto& u : kUnsupported)
    if (key == u.key) return u.why;
  return nullptr;
}

Polygon readFootprintNode(ParamReader& r, const std::string& path) {
  const YAML::Node n = r.node(path);
  YAML::Node list = n;
  if (n.IsScalar()) {
    try {
      return parseFootprint(n.Scalar());
    } catch (const std::exception& e) {
      r.fail(path, e.what());
    }
  }
  if (!list.IsSequence() || list.size() < 3) r.fail(path, "expected a list of at least 3 [x, y]");
  Polygon polygon;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node p = list[i];
    double x = 0.0, y = 0.0;
    if (!p.IsSequence() || p.size() != 2 || !YAML::convert<double>::decode(p[0], x) ||
        !YAML::convert<double>::decode(p[1], y) || !std::isfinite(x) || !std::isfinite(y)) {
      r.fail(path, "point " + std::to_string(i) + " is not [x, y] with finite numbers");
    }
    polygon.push_back({x, y});
  }
  return polygon;
}

// costmap_2d looks the footprint up from the costmap's namespace upwards (searchParam).
Polygon readCostmapFootprint(ParamReader& r, const std::string& ns) {
  Polygon footprint;
  bool found = false;
  for (const std::string& scope : {ns, std::string()}) {
    if (r.has(join(scope, "footprint"))) {
      footprint = readFootprintNode(r, join(scope, "footprint"));
      if (r.has(join(scope, "robot_radius")))
        r.warn(join(scope, "robot_radius"), "ignored: footprint is set");
      r.markRead(join(scope, "robot_radius"));
      found = true;
      break;
    }
    if (r.has(join(scope, "robot_radius"))) {
      footprint = circleFootprint(r.number(join(scope, "robot_radius"), 0.46, 1e-3, 100.0));
      found = true;
      break;
    }
  }
  if (!found) footprint = circleFootprint(0.46);  // costmap_2d's default robot_radius
  double padding = 0.01;                          // costmap_2d's default footprint_padding
  for (const std::string& scope : {ns, std::string()}) {
    if (r.has(join(scope, "footprint_padding"))) {
      padding = r.number(join(scope, "footprint_padding"), padding, 0.0, 10.0);
      break;
    }
  }
  for (Point2& p : footprint) {  // costmap_2d's padFootprint
    p.x += (p.x > 0 ? 1 : p.x < 0 ? -1 : 0) * padding;
    p.y += (p.y > 0 ? 1 : p.y < 0 ? -1 : 0) * padding;
  }
  return footprint;
}

const char* kStaticLayer = "costmap_2d::StaticLayer";
const char* kObstacleLayer = "costmap_2d::ObstacleLayer";
const char* kVoxelLayer = "costmap_2d::VoxelLayer";
const char* kInflationLayer = "costmap_2d::InflationLayer";

void readSources(ParamReader& r, const std::string& layer_ns, double obstacle_range,
                 double raytrace_range, std::vector<ObservationSource>& sources) {
  const std::string list = r.text(join(layer_ns, "observation_sources"), "");
  std::istringstream names(list);
  std::string source;
  while (names >> source) {
    const std::string ns = join(layer_ns, source);
    if (!r.has(ns)) {
      r.warn(join(layer_ns, "observation_sources"), "source '" + source +
                                                        "' has no parameters at " + r.name(ns) +
                                                        "; its topic is '" + source + "'");
    }
    const std::string type = r.text(join(ns, "data_type"), "PointCloud");
    if (type != "LaserScan") {
      r.warn(join(ns, "data_type"),
             "'" + type + "' is not supported (only LaserScan); source " + source + " ignored");
      r.markRead(ns);
      continue;
    }
    ObservationSource s;
    s.name = source;
    s.topic = r.text(join(ns, "topic"), source);
    s.sensor_frame = r.text(join(ns, "sensor_frame"), "");
    s.marking = r.flag(join(ns, "marking"), true);
    s.clearing = r.flag(join(ns, "clearing"), false);
    s.obstacle_range_m = r.number(join(ns, "obstacle_range"), obstacle_range, 0.0, 1e4);
    s.raytrace_range_m = r.number(join(ns, "raytrace_range"), raytrace_range, 0.0, 1e4);
    s.inf_is_valid = r.flag(join(ns, "inf_is_valid"), false);
    sources.push_back(s);
  }
}

CostmapConfig readCostmap(ParamReader& r, const std::string& ns, bool local) {
  CostmapConfig c;
  CostmapParams& p = c.params;
  c.global_frame = r.text(join(ns, "global_frame"), "map");
  c.robot_base_frame = r.text(join(ns, "robot_base_frame"), "base_link");
  c.transform_tolerance_s = r.number(join(ns, "transform_tolerance"), 0.3, 0.0, 1e3);
  c.publish_frequency_hz = r.number(join(ns, "publish_frequency"), 0.0, 0.0, 1e3);
  p.rolling_window = r.flag(join(ns, "rolling_window"), false);
  p.width_m = r.number(join(ns, "width"), 10.0, 0.1, 1e5);
  p.height_m = r.number(join(ns, "height"), 10.0, 0.1, 1e5);
  p.resolution_m = r.number(join(ns, "resolution"), 0.05, 1e-3, 10.0);
  r.flag(join(ns, "always_send_full_costmap"), true);  // it always is
  const std::string map_type = r.text(join(ns, "map_type"), "costmap");
  if (map_type != "costmap")
    r.warn(join(ns, "map_type"), "'" + map_type + "' is read as 'costmap' (2-D)");
  p.footprint = readCostmapFootprint(r, ns);
  (void)local;

  // Layers: the plugins list, or costmap_2d's pre-plugin layout (static layer if static_map,
  // then the obstacle and inflation layers, parameters in the costmap's namespace).
  std::string static_ns, obstacle_ns, inflation_ns;
  const bool plugins = r.has(join(ns, "plugins"));
  if (plugins) {
    const YAML::Node list = r.node(join(ns, "plugins"));
    if (!list.IsSequence()) r.fail(join(ns, "plugins"), "expected a list of {name, type}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = join(ns, "plugins") + "[" + std::to_string(i) + "]";
      if (!list[i].IsMap() || !list[i]["name"] || !list[i]["type"]) {
        r.fail(where, "expected {name: ..., type: ...}");
      }
      const std::string name = list[i]["name"].as<std::string>();
      const std::string type = list[i]["type"].as<std::string>();
      if (type == kStaticLayer) {
        static_ns = join(ns, name);
      } else if (type == kObstacleLayer || type == kVoxelLayer) {
        if (type == kVoxelLayer)
          r.warn(where, "costmap_2d::VoxelLayer is read as a 2-D ObstacleLayer");
        obstacle_ns = join(ns, name);
      } else if (type == kInflationLayer) {
        inflation_ns = join(ns, name);
      } else {
        r.warn(where, "layer type '" + type + "' is not supported; layer '" + name + "' ignored");
        r.markRead(join(ns, name));
      }
    }
    for (const char* old : {"static_map", "obstacle_range", "raytrace_range", "observation_sources",
                            "inflation_radius", "cost_scaling_factor", "track_unknown_space",
                            "lethal_cost_threshold", "map_topic"}) {
      if (r.has(join(ns, old))) {
        r.warn(join(ns, old), "ignored: plugins is set, so this belongs in a layer's namespace");
        r.markRead(join(ns, old));
      }
    }
  } else {
    if (r.flag(join(ns, "static_map"), true)) static_ns = join(ns, "static_layer");
    obstacle_ns = join(ns, "obstacle_layer");
    inflation_ns = join(ns, "inflation_layer");
  }
  // A pre-plugin key in the costmap's namespace wins over the layer's own (loadOldParameters).
  auto layerKey = [&](const std::string& layer_ns, const char* key) {
    return !plugins && r.has(join(ns, key)) ? join(ns, key) : join(layer_ns, key);
  };

  p.use_static_layer = !static_ns.empty() && r.flag(join(static_ns, "enabled"), true);
  if (!static_ns.empty()) {
    const bool track = r.flag(layerKey(static_ns, "track_unknown_space"), true);
    p.track_unknown_space = track;
    p.lethal_threshold = r.integer(layerKey(static_ns, "lethal_cost_threshold"), 100, 1, 255);
    p.trinary_costmap = r.flag(join(static_ns, "trinary_costmap"), true);
    c.map_topic = r.text(layerKey(static_ns, "map_topic"), "map");
  }
  p.use_obstacle_layer = !obstacle_ns.empty() && r.flag(join(obstacle_ns, "enabled"), true);
  if (!obstacle_ns.empty()) {
    p.obstacle_range_m = r.number(layerKey(obstacle_ns, "obstacle_range"), 2.5, 0.0, 1e4);
    p.raytrace_range_m = r.number(layerKey(obstacle_ns, "raytrace_range"), 3.0, 0.0, 1e4);
    if (r.has(layerKey(obstacle_ns, "track_unknown_space"))) {
      r.flag(layerKey(obstacle_ns, "track_unknown_space"), false);
      if (plugins || static_ns.empty()) {
        r.warn(
            layerKey(obstacle_ns, "track_unknown_space"),
            "the obstacle layer marks free and lethal only; unknown space is the static layer's");
      }
    }
    const std::string sources_ns =
        !plugins && r.has(join(ns, "observation_sources")) ? ns : obstacle_ns;
    readSources(r, sources_ns, p.obstacle_range_m, p.raytrace_range_m, c.sources);
  }
  p.use_inflation_layer = !inflation_ns.empty() && r.flag(join(inflation_ns, "enabled"), true);
  if (!inflation_ns.empty()) {
    p.inflation_radius_m = r.number(layerKey(inflation_ns, "inflation_radius"), 0.55, 0.0, 100.0);
    p.cost_scaling_factor = r.number(layerKey(inflation_ns, "cost_scaling_factor"), 10.0, 0.0, 1e4);
    p.inflate_unknown = r.flag(join(inflation_ns, "inflate_unknown"), false);
  }
  return c;
}

// shoring_nav's own keys: a goal is reached once the base stands, and approached along its
// heading (navigator.h).
void readGoalStop(ParamReader& r, NavigatorParams& n) {
  n.goal_stop_vel = r.number("goal_stop_vel", n.goal_stop_vel, 0.0, 10.0);
  n.goal_stop_vel_theta = r.number("goal_stop_vel_theta", n.goal_stop_vel_theta, 0.0, 10.0);
  n.goal_approach_distance =
      r.number("goal_approach_distance", n.goal_approach_distance, 0.0, 10.0);
}

void readNavigator(ParamReader& r, MoveBaseConfig& c) {
  NavigatorParams& n = c.navigator;
  c.controller_frequency_hz = r.number("controller_frequency", 20.0, 0.1, 1000.0);
  n.planner_frequency = r.number("planner_frequency", 0.0, 0.0, 1000.0);
  n.planner_patience = r.number("planner_patience", 5.0, 0.0, 1e6);
  n.controller_patience = r.number("controller_patience", 15.0, 0.0, 1e6);
  n.max_planning_retries = r.integer("max_planning_retries", -1, -1, 1000000);
  n.oscillation_timeout = r.number("oscillation_timeout", 0.0, 0.0, 1e6);
  n.oscillation_distance = r.number("oscillation_distance", 0.5, 0.0, 1e3);
  readGoalStop(r, n);
  n.recovery_behavior_enabled = r.flag("recovery_behavior_enabled", true);
  n.clearing_rotation_allowed = r.flag("clearing_rotation_allowed", true);
  n.recovery_time_limit_s = r.number("recovery_time_limit_s", n.recovery_time_limit_s, 0.1, 3600.0);
  n.conservative_reset_dist = r.number("conservative_reset_dist", 3.0, 0.0, 1e4);
  // The back-out recovery (navigator.h), this package's: off (0 m) unless asked for.
  n.backout_distance_m = r.number("backout_distance_m", n.backout_distance_m, 0.0, 5.0);
  n.backout_speed_mps = r.number("backout_speed_mps", n.backout_speed_mps, 0.01, 1.0);
  n.backout_check_distance_m =
      r.number("backout_check_distance_m", n.backout_check_distance_m, 0.01, 1.0);
  n.controller_period = 1.0 / c.controller_frequency_hz;
}

void readGlobalPlanner(ParamReader& r, MoveBaseConfig& c) {
  c.base_global_planner = r.text("base_global_planner", "global_planner/GlobalPlanner");
  GlobalPlannerParams& g = c.planner;
  if (c.base_global_planner == "global_planner/GlobalPlanner") {
    c.global_planner_name = "GlobalPlanner";
    g.use_dijkstra = r.flag("GlobalPlanner/use_dijkstra", false);
    g.neutral_cost = r.number("GlobalPlanner/neutral_cost", 50.0, 1.0, 252.0);
    g.cost_factor = r.number("GlobalPlanner/cost_factor", 3.0, 0.0, 1e3);
    g.lethal_cost = static_cast<uint8_t>(r.integer("GlobalPlanner/lethal_cost", 253, 1, 255));
    g.allow_unknown = r.flag("GlobalPlanner/allow_unknown", true);
    g.default_tolerance_m = r.number("GlobalPlanner/default_tolerance", 0.0, 0.0, 1e3);
    g.smooth_path = r.flag("GlobalPlanner/smooth_path", true);
  } else if (c.base_global_planner == "navfn/NavfnROS") {
    // navfn's cell cost: COST_NEUTRAL 50 + COST_FACTOR 0.8 * cost, lethal from 253.
    c.global_planner_name = "NavfnROS";
    g.neutral_cost = 50.0;
    g.cost_factor = 0.8;
    g.lethal_cost = 253;
    g.allow_unknown = r.flag("NavfnROS/allow_unknown", true);
    g.default_tolerance_m = r.number("NavfnROS/default_tolerance", 0.0, 0.0, 1e3);
  } else {
    r.fail("base_global_planner", "'" + c.base_global_planner +
                                      "' is not built here; use global_planner/GlobalPlanner or "
                                      "navfn/NavfnROS");
  }
  for (const char* other : {"GlobalPlanner", "NavfnROS"}) {
    if (c.global_planner_name != other && r.has(other)) {
      r.warn(other, std::string("ignored: base_global_planner is ") + c.base_global_planner);
      r.markRead(other);
    }
  }
}

// The local planner's last stretch to the goal (shoring_nav's own keys beside DWAPlannerROS's
// latch_xy_goal_tolerance): see local_planner.h.
void readFinalApproach(ParamReader& r, LocalPlannerParams& l, const std::string& d) {
  l.latch_xy_goal_tolerance = r.flag(d + "latch_xy_goal_tolerance", l.latch_xy_goal_tolerance);
  l.final_approach_distance =
      r.number(d + "final_approach_distance", l.final_approach_distance, 0.0, 10.0);
  l.final_approach_max_vel =
      r.number(d + "final_approach_max_vel", l.final_approach_max_vel, 0.01, 10.0);
  l.command_latency_s = r.number(d + "command_latency_s", l.command_latency_s, 0.0, 1.0);
}

void readLocalPlanner(ParamReader& r, MoveBaseConfig& c) {
  c.base_local_planner = r.text("base_local_planner", "dwa_local_planner/DWAPlannerROS");
  if (c.base_local_planner != "dwa_local_planner/DWAPlannerROS") {
    r.fail("base_local_planner",
           "'" + c.base_local_planner + "' is not built here; use dwa_local_planner/DWAPlannerROS");
  }
  c.local_planner_name = "DWAPlannerROS";
  LocalPlannerParams& l = c.controller;
  const std::string d = "DWAPlannerROS/";
  l.max_vel_x = r.number(d + "max_vel_x", l.max_vel_x, 0.0, 100.0);
  l.min_vel_x = r.number(d + "min_vel_x", l.min_vel_x, -100.0, l.max_vel_x);
  // DWAPlannerROS has max_vel_theta (max_rot_vel in older releases).
  l.max_vel_theta = r.number(d + "max_rot_vel", l.max_vel_theta, 0.0, 100.0);
  l.max_vel_theta = r.number(d + "max_vel_theta", l.max_vel_theta, 0.0, 100.0);
  l.min_vel_theta = r.number(d + "min_rot_vel", l.min_vel_theta, 0.0, 100.0);
  l.min_vel_theta = r.number(d + "min_vel_theta", l.min_vel_theta, 0.0, 100.0);
  l.min_vel_trans = r.number(d + "min_trans_vel", l.min_vel_trans, 0.0, 100.0);
  l.min_vel_trans = r.number(d + "min_vel_trans", l.min_vel_trans, 0.0, 100.0);
  l.acc_lim_x = r.number(d + "acc_lim_x", l.acc_lim_x, 1e-3, 1e3);
  l.acc_lim_theta = r.number(d + "acc_lim_theta", l.acc_lim_theta, 1e-3, 1e3);
  l.sim_time = r.number(d + "sim_time", l.sim_time, 0.05, 60.0);
  l.sim_granularity = r.number(d + "sim_granularity", l.sim_granularity, 1e-3, 10.0);
  l.angular_sim_granularity =
      r.number(d + "angular_sim_granularity", l.angular_sim_granularity, 1e-3, 10.0);
  l.vx_samples = r.integer(d + "vx_samples", l.vx_samples, 1, 1000);
  l.vth_samples = r.integer(d + "vth_samples", l.vth_samples, 1, 1000);
  l.path_distance_bias = r.number(d + "path_distance_bias", l.path_distance_bias, 0.0, 1e6);
  l.goal_distance_bias = r.number(d + "goal_distance_bias", l.goal_distance_bias, 0.0, 1e6);
  l.occdist_scale = r.number(d + "occdist_scale", l.occdist_scale, 0.0, 1e6);
  l.forward_point_distance =
      r.number(d + "forward_point_distance", l.forward_point_distance, 0.0, 100.0);
  l.xy_goal_tolerance = r.number(d + "xy_goal_tolerance", l.xy_goal_tolerance, 1e-4, 100.0);
  l.yaw_goal_tolerance = r.number(d + "yaw_goal_tolerance", l.yaw_goal_tolerance, 1e-4, 7.0);
  l.oscillation_reset_dist =
      r.number(d + "oscillation_reset_dist", l.oscillation_reset_dist, 0.0, 100.0);
  l.oscillation_reset_angle =
      r.number(d + "oscillation_reset_angle", l.oscillation_reset_angle, 0.0, 7.0);
  readFinalApproach(r, l, d);
  // A differential drive: sideways motion must be zero.
  for (const char* key : {"max_vel_y", "min_vel_y", "acc_lim_y", "vy_samples"}) {
    const std::string path = d + key;
    if (!r.has(path)) continue;
    const double v = r.number(path, 0.0, -1e6, 1e6);
    const bool neutral = std::string(key) == "vy_samples" ? v <= 1.0 : v == 0.0;
    if (!neutral) r.warn(path, "the base is a differential drive: no sideways motion; ignored");
  }
  if (r.has("TrajectoryPlannerROS")) {
    r.warn("TrajectoryPlannerROS",
           "ignored: base_local_planner is dwa_local_planner/DWAPlannerROS");
    r.markRead("TrajectoryPlannerROS");
  }
  l.sim_period = 1.0 / c.controller_frequency_hz;
}
}  // namespace

MoveBaseConfig readMoveBaseConfig(const YAML::Node& params, const std::string& prefix,
                                  std::vector<std::string>& warnings) {
  ParamReader r(params, prefix);
  MoveBaseConfig c;
  readNavigator(r, c);
  readGlobalPlanner(r, c);
  readLocalPlanner(r, c);
  // The two frames of the node (our addition, so that a launch file can set the global frame
  // once): `global_frame` and `robot_base_frame` at the top are the defaults of the costmaps'.
  const std::string top_global = r.text("global_frame", "");
  const std::string top_base = r.text("robot_base_frame", "");
  c.global_costmap = readCostmap(r, "global_costmap", false);
  c.local_costmap = readCostmap(r, "local_costmap", true);
  if (!top_global.empty()) {
    if (r.has("global_costmap/global_frame") && c.global_costmap.global_frame != top_global) {
      r.warn("global_costmap/global_frame",
             "overridden by " + r.name("global_frame") + " (" + top_global + ")");
    }
    c.global_costmap.global_frame = top_global;
    if (!r.has("local_costmap/global_frame")) c.local_costmap.global_frame = top_global;
  }
  if (!top_base.empty()) {
    c.global_costmap.robot_base_frame = top_base;
    c.local_costmap.robot_base_frame = top_base;
  }
  if (c.global_costmap.params.rolling_window) {
    r.warn("global_costmap/rolling_window",
           "a rolling global costmap is not supported; it covers the map");
    c.global_costmap.params.rolling_window = false;
  }
  if (c.local_costmap.global_frame != c.global_costmap.global_frame &&
      c.local_costmap.params.use_static_layer) {
    r.warn("local_costmap", "the static layer (the map, frame " + c.global_costmap.global_frame +
                                ") is not drawn into a local costmap in frame " +
                                c.local_costmap.global_frame + "; the local costmap has none");
    c.local_costmap.params.use_static_layer = false;
  }
  // The straight run to the goal ends the global plan; its start counts as passed within
  // 0.15 m (Navigator::passVia). A final approach that does not reach beyond that leaves a base
  // just passed the start to the rollouts, which can turn it onto the goal sideways.
  const double run_m = c.navigator.goal_approach_distance;
  const double approach_m = c.controller.final_approach_distance;
  if (run_m > 0.0 && approach_m > 0.0 && approach_m < run_m + 0.15) {
    r.warn(c.local_planner_name + "/final_approach_distance",
           std::to_string(approach_m) + " m is shorter than goal_approach_distance (" +
               std::to_string(run_m) +
               " m) + 0.15 m: a base that has just passed the start of the straight run "
               "may be left to the rollouts");
  }
  // The costmap's own copy of the planner's lethal threshold: nothing else to check.
  for (const std::string& key : r.unread()) {
    const char* why = unsupportedReason(key);
    r.warn(key,
           why ? std::string("not supported (") + why + "); ignored"
               : std::string("not a parameter of move_base, its costmaps or planners; ignored"));
  }
  warnings = r.warnings;
  return c;
}

}  // namespace shoring_nav
