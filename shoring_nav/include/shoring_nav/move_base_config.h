// move_base's parameters in the layout its users write: the costmaps' parameters under
// global_costmap/ and local_costmap/ (footprint or robot_radius, either the `plugins` list with
// each layer's parameters under the layer's name, or the pre-plugin keys directly in the costmap
// namespace: obstacle_range, raytrace_range, observation_sources with one namespace per source,
// inflation_radius, cost_scaling_factor, static_map, ...), the planners chosen by
// base_global_planner / base_local_planner with their parameters under the planner's name
// (GlobalPlanner/, NavfnROS/, DWAPlannerROS/), and move_base's own keys at the top.
//
// ROS-free: the node turns the parameter server's tree into a YAML::Node. Every key that is read
// is checked (type, finite, range; a bad one throws ConfigError naming it); every key that is not
// supported gets a warning naming it, nothing falls back silently.
#pragma once

#include <yaml-cpp/yaml.h>

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "shoring_nav/costmap.h"
#include "shoring_nav/global_planner.h"
#include "shoring_nav/local_planner.h"
#include "shoring_nav/navigator.h"

namespace shoring_nav {

class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Reads typed values out of a parameter tree by slash-separated path and remembers which keys
// were read, so that the rest can be reported.
class ParamReader {
 public:
  // prefix: what a key's name starts with in messages (e.g. "/move_base/").
  ParamReader(const YAML::Node& root, std::string prefix);

  bool has(const std::string& path) const;
  // Each reads the key if present (marking it read), else returns the fallback. Throw
  // ConfigError naming the key for a wrong type, a non-finite number or one out of range.
  double number(const std::string& path, double fallback, double min, double max);
  int integer(const std::string& path, int fallback, int min, int max);
  bool flag(const std::string& path, bool fallback);
  std::string text(const std::string& path, const std::string& fallback);
  // The raw node (marked read with everything below it); an undefined node if absent.
  YAML::Node node(const std::string& path);
  void markRead(const std::string& path);

  std::string name(const std::string& path) const { return prefix_ + path; }
  [[noreturn]] void fail(const std::string& path, const std::string& problem) const;
  void warn(const std::string& path, const std::string& problem);
  // Keys (leaves: scalars and lists) present in the tree and never read.
  std::vector<std::string> unread() const;

  std::vector<std::string> warnings;

 private:
  YAML::Node find(const std::string& path) const;
  bool isRead(const std::string& path) const;

  YAML::Node root_;
  std::string prefix_;
  std::set<std::string> read_;
};

// One entry of an obstacle layer's observation_sources.
struct ObservationSource {
  std::string name;
  std::string topic;  // default: the source's name, as costmap_2d
  std::string sensor_frame;  // empty: the message's frame
  bool marking = true;
  bool clearing = false;  // costmap_2d's default
  double obstacle_range_m = 2.5;
  double raytrace_range_m = 3.0;
  bool inf_is_valid = false;  // REP 117 +inf readings are taken as max range
};

struct CostmapConfig {
  CostmapParams params;
  std::string global_frame = "map";
  std::string robot_base_frame = "base_link";
  double transform_tolerance_s = 0.3;
  double publish_frequency_hz = 0.0;
  std::string map_topic = "map";
  std::vector<ObservationSource> sources;  // LaserScan sources of the obstacle layer
};

struct MoveBaseConfig {
  std::string base_global_planner = "global_planner/GlobalPlanner";
  std::string base_local_planner = "dwa_local_planner/DWAPlannerROS";
  std::string global_planner_name = "GlobalPlanner";  // namespace of its parameters and plan
  std::string local_planner_name = "DWAPlannerROS";
  double controller_frequency_hz = 20.0;
  NavigatorParams navigator;
  GlobalPlannerParams planner;
  LocalPlannerParams controller;
  CostmapConfig global_costmap;
  CostmapConfig local_costmap;
};

// Reads the move_base namespace `params` (prefix names it in messages). Unsupported keys end
// up in warnings, each naming its key; a bad value throws ConfigError naming its key.
MoveBaseConfig readMoveBaseConfig(const YAML::Node& params, const std::string& prefix,
                                  std::vector<std::string>& warnings);

}  // namespace shoring_nav
