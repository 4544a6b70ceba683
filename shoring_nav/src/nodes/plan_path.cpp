// plan_path MAP.yaml SX SY SYAW GX GY GYAW [options]: loads a map, inflates it, plans once and
// prints the result. Exit status: 0 path found, 1 no path, 2 bad input.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "shoring_nav/costmap.h"
#include "shoring_nav/global_planner.h"
#include "shoring_nav/map.h"

namespace {

const char* kUsage =
    "usage: plan_path MAP.yaml SX SY SYAW GX GY GYAW [--footprint-radius R] [--footprint "
    "'[[x,y],...]']\n"
    "                 [--inflation-radius R] [--cost-scaling-factor F] [--resolution R]\n"
    "                 [--dijkstra | --astar (default)] [--tolerance T] [--no-smooth] [--json] "
    "[--print-path]\n"
    "Plans on the inflated map (costmap_2d costs, navfn-style cell costs). Exit status: 0 path "
    "found, 1 no path, 2 bad input.\n";

const char* const kPoseNames[6] = {"SX", "SY", "SYAW", "GX", "GY", "GYAW"};

std::string jsonEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

bool parseNumber(const std::string& text, double& value) {
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size();
}

int badInput(const std::string& message, bool json) {
  if (json) {
    std::cout << "{\"found\": false, \"length_m\": 0, \"seconds\": 0, \"reason\": \"bad_input\", "
                 "\"message\": \""
              << jsonEscape(message) << "\"}" << std::endl;
  }
  std::cerr << "plan_path: " << message << "\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  bool json = false, print_path = false;
  shoring_nav::CostmapParams costmap_params;
  costmap_params.use_obstacle_layer = false;
  shoring_nav::GlobalPlannerParams planner_params;
  double resolution = 0.0, tolerance = 0.0;
  std::vector<std::string> args(argv + 1, argv + argc);
  for (const auto& a : args) json = json || a == "--json";
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    // The option's number, finite and within [low, high], or bad input naming the option.
    auto value = [&](double& out, double low, double high) {
      if (i + 1 >= args.size() || !parseNumber(args[i + 1], out)) {
        throw std::invalid_argument(a + " needs a number");
      }
      if (!(out >= low && out <= high)) {
        std::ostringstream text;
        text << a << " is " << args[i + 1] << ": give a finite number in [" << low << ", " << high
             << "]";
        throw std::invalid_argument(text.str());
      }
      ++i;
    };
    try {
      double v = 0.0;
      if (a == "--json") {
      } else if (a == "--print-path") {
        print_path = true;
      } else if (a == "--astar") {
        planner_params.use_dijkstra = false;
      } else if (a == "--dijkstra") {
        planner_params.use_dijkstra = true;
      } else if (a == "--no-smooth") {
        planner_params.smooth_path = false;
      } else if (a == "--footprint-radius") {
        value(v, 1e-3, 50.0);
        costmap_params.footprint = shoring_nav::circleFootprint(v);
      } else if (a == "--footprint") {
        if (i + 1 >= args.size()) throw std::invalid_argument("--footprint needs a polygon");
        costmap_params.footprint = shoring_nav::parseFootprint(args[++i]);
        for (const auto& q : costmap_params.footprint) {
          if (!(std::abs(q.x) <= 50.0 && std::abs(q.y) <= 50.0)) {
            throw std::invalid_argument("--footprint '" + args[i] +
                                        "': every point must be finite within 50 m");
          }
        }
      } else if (a == "--inflation-radius") {
        value(costmap_params.inflation_radius_m, 0.0, 100.0);
      } else if (a == "--cost-scaling-factor") {
        value(costmap_params.cost_scaling_factor, 0.0, 1e4);
      } else if (a == "--resolution") {
        value(resolution, shoring_nav::kMinResolutionM, shoring_nav::kMaxResolutionM);
      } else if (a == "--tolerance") {
        // Any finite tolerance: the planner's search is bounded by the map, not by it.
        value(tolerance, 0.0, std::numeric_limits<double>::max());
      } else if (a == "-h" || a == "--help") {
        std::cout << kUsage;
        return 0;
      } else if (a.size() > 1 && a[0] == '-' && !std::isdigit(static_cast<unsigned char>(a[1])) &&
                 a[1] != '.') {
        throw std::invalid_argument("unknown option " + a);
      } else {
        positional.push_back(a);
      }
    } catch (const std::invalid_argument& e) {
      std::cerr << kUsage;
      return badInput(e.what(), json);
    }
  }
  if (positional.size() != 7) {
    std::cerr << kUsage;
    return badInput(
        "expected MAP.yaml and 6 numbers, got " + std::to_string(positional.size()) + " arguments",
        json);
  }
  double pose[6];
  for (int k = 0; k < 6; ++k) {
    if (!parseNumber(positional[k + 1], pose[k])) {
      return badInput("not a number: '" + positional[k + 1] + "'", json);
    }
    if (!(std::abs(pose[k]) <= (k % 3 == 2 ? 100.0 : shoring_nav::kMaxOriginM))) {
      return badInput(std::string(kPoseNames[k]) + " is " + positional[k + 1] +
                          ": give a finite number" + (k % 3 == 2 ? " of radians" : " of metres"),
                      json);
    }
  }
  try {
    shoring_nav::OccupancyMap map = shoring_nav::loadMap(positional[0]);
    if (resolution > 0.0) map = shoring_nav::resampleMap(map, resolution);
    costmap_params.resolution_m = map.resolution_m;
    shoring_nav::LayeredCostmap costmap(costmap_params);
    costmap.setStaticMap(map);
    costmap.update();
    shoring_nav::GlobalPlanner planner(planner_params);
    const auto t0 = std::chrono::steady_clock::now();
    const shoring_nav::PlanResult result = planner.makePlan(
        costmap.costmap(), {pose[0], pose[1], pose[2]}, {pose[3], pose[4], pose[5]}, tolerance);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::ostringstream out;
    out.precision(6);
    if (json) {
      out << "{\"found\": " << (result.found() ? "true" : "false")
          << ", \"length_m\": " << result.length_m << ", \"seconds\": " << seconds
          << ", \"reason\": \""
          << (result.found() ? "" : shoring_nav::planStatusName(result.status))
          << "\", \"message\": \"" << jsonEscape(result.reason)
          << "\", \"cost\": " << result.grid_cost
          << ", \"expanded_cells\": " << result.expanded_cells
          << ", \"poses\": " << result.poses.size();
      if (print_path) {
        out << ", \"path\": [";
        for (std::size_t k = 0; k < result.poses.size(); ++k) {
          const auto& p = result.poses[k];
          out << (k ? ", " : "") << "[" << p.x << ", " << p.y << ", " << p.yaw << "]";
        }
        out << "]";
      }
      out << "}";
    } else if (result.found()) {
      out << "path found: " << result.poses.size() << " poses, " << result.length_m << " m, "
          << seconds << " s";
      if (print_path) {
        for (const auto& p : result.poses) out << "\n" << p.x << " " << p.y << " " << p.yaw;
      }
    } else {
      out << "no path (" << shoring_nav::planStatusName(result.status) << "): " << result.reason;
    }
    if (!(std::cout << out.str() << std::endl)) {  // `plan_path ... >&-`: the result is lost
      std::cerr << "plan_path: cannot write the result: standard output is closed\n";
      return 2;
    }
    return result.found() ? 0 : 1;
  } catch (const shoring_nav::MapError& e) {
    return badInput(e.what(), json);
  } catch (const std::invalid_argument& e) {
    return badInput(e.what(), json);
  } catch (const std::bad_alloc&) {
    return badInput("out of memory for this map and these parameters", json);
  }
}
