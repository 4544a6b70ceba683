// nav_bench: measurements for bench/global_planner (not a test; prints JSON lines).
//   nav_bench planner MAP.yaml [--resolution R] [--pairs N] [--seed S] [--costs FILE]
//       [--pairs-file FILE]
//     random start/goal pairs in free space; per pair Dijkstra and A* time, grid cost, lengths.
//     --costs writes the inflated cost grid: "W H\n" then W*H bytes, row 0 = lowest y.
//     --pairs-file writes the pairs, one "SX SY GX GY" (cells) per line, for another planner.
//   nav_bench costmap MAP.yaml [--resolution R] [--updates N] [--seed S]
//     costmap update time from one 541-beam scan: rolling 3 m and 6 m windows, global map.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "shoring_nav/costmap.h"
#include "shoring_nav/diff_drive_sim.h"
#include "shoring_nav/global_planner.h"
#include "shoring_nav/map.h"

using namespace shoring_nav;

namespace {
double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

CostmapParams benchCostmapParams(double resolution) {
  CostmapParams p;
  p.footprint = parseFootprint("[[0.35, 0.25], [-0.35, 0.25], [-0.35, -0.25], [0.35, -0.25]]");
  p.resolution_m = resolution;
  p.inflation_radius_m = 0.55;
  p.cost_scaling_factor = 10.0;
  return p;
}

std::vector<Pose2D> freePoses(const Costmap2D& c, int count, std::mt19937& rng) {
  std::vector<uint32_t> free;
  for (uint32_t i = 0; i < c.data().size(); ++i)
    if (c.data()[i] == costs::kFree) free.push_back(i);
  std::uniform_int_distribution<std::size_t> pick(0, free.size() - 1);
  std::vector<Pose2D> poses;
  for (int k = 0; k < count; ++k) {
    const uint32_t i = free[pick(rng)];
    Pose2D p;
    c.mapToWorld(i % c.width(), i / c.width(), p.x, p.y);
    poses.push_back(p);
  }
  return poses;
}

double gridLength(const Costmap2D& c, const std::vector<uint32_t>& cells) {
  double length = 0.0;
  for (std::size_t k = 1; k < cells.size(); ++k) {
    const int dx = int(cells[k] % c.width()) - int(cells[k - 1] % c.width());
    const int dy = int(cells[k] / c.width()) - int(cells[k - 1] / c.width());
    length += std::hypot(dx, dy) * c.resolution();
  }
  return length;
}

int planner(const OccupancyMap& map, int pairs, unsigned seed, const std::string& costs_file,
            const std::string& pairs_file) {
  const auto t0 = std::chrono::steady_clock::now();
  LayeredCostmap costmap(benchCostmapParams(map.resolution_m));
  costmap.setStaticMap(map);
  costmap.update();
  const Costmap2D& c = costmap.costmap();
  std::printf(
      "{\"kind\": \"setup\", \"width\": %u, \"height\": %u, \"resolution\": %g, "
      "\"inflation_seconds\": %.6f}\n",
      c.width(), c.height(), c.resolution(), seconds(t0));
  if (!costs_file.empty()) {
    std::ofstream out(costs_file, std::ios::binary);
    out << c.width() << " " << c.height() << "\n";
    out.write(reinterpret_cast<const char*>(c.data().data()), c.data().size());
  }
  std::mt19937 rng(seed);
  const std::vector<Pose2D> starts = freePoses(c, pairs, rng), goals = freePoses(c, pairs, rng);
  GlobalPlannerParams dp, ap;  // ap: the default (A*)
  dp.use_dijkstra = true;
  std::ofstream pairs_out;
  if (!pairs_file.empty()) pairs_out.open(pairs_file);
  GlobalPlanner dijkstra(dp), astar(ap);
  for (int k = 0; k < pairs; ++k) {
    auto t = std::chrono::steady_clock::now();
    const PlanResult d = dijkstra.makePlan(c, starts[k], goals[k]);
    const double td = seconds(t);
    t = std::chrono::steady_clock::now();
    const PlanResult a = astar.makePlan(c, starts[k], goals[k]);
    const double ta = seconds(t);
    unsigned sx, sy, gx, gy;
    c.worldToMap(starts[k].x, starts[k].y, sx, sy);
    c.worldToMap(goals[k].x, goals[k].y, gx, gy);
    if (pairs_out) pairs_out << sx << " " << sy << " " << gx << " " << gy << "\n";
    std::printf(
        "{\"kind\": \"pair\", \"start\": [%u, %u], \"goal\": [%u, %u], \"found\": %s, "
        "\"dijkstra_s\": %.6f, \"astar_s\": %.6f, \"dijkstra_cost\": %.4f, "
        "\"astar_cost\": %.4f, \"grid_length_m\": %.4f, \"smoothed_length_m\": %.4f, "
        "\"dijkstra_expanded\": %zu, \"astar_expanded\": %zu, \"poses\": %zu}\n",
        sx, sy, gx, gy, a.found() ? "true" : "false", td, ta, d.grid_cost, a.grid_cost,
        gridLength(c, a.cells), a.length_m, d.expanded_cells, a.expanded_cells, a.poses.size());
  }
  return 0;
}

int costmapBench(const OccupancyMap& map, int updates, unsigned seed) {
  // Scans from random free poses, ray-cast in the map (541 beams over 270 degrees, 20 m).
  LayeredCostmap global(benchCostmapParams(map.resolution_m));
  global.setStaticMap(map);
  global.update();
  std::mt19937 rng(seed);
  const std::vector<Pose2D> poses = freePoses(global.costmap(), updates, rng);
  DiffDriveSim sim(map);
  std::vector<LaserScan> scans;
  for (const Pose2D& p : poses) {
    sim.setPose(p);
    LaserScan s;
    s.sensor_pose = p;
    s.angle_min_rad = sim.laser().angle_min_rad;
    s.angle_increment_rad = (sim.laser().angle_max_rad - sim.laser().angle_min_rad) / 540.0;
    s.range_min_m = sim.laser().range_min_m;
    s.range_max_m = sim.laser().range_max_m;
    s.ranges_m = sim.scan();
    scans.push_back(std::move(s));
  }
  for (double window : {3.0, 6.0}) {
    CostmapParams p = benchCostmapParams(map.resolution_m);
    p.rolling_window = true;
    p.width_m = p.height_m = window;
    LayeredCostmap local(p);
    local.setStaticMap(map);
    for (const LaserScan& s : scans) {
      const auto t = std::chrono::steady_clock::now();
      local.updateOrigin(s.sensor_pose.x, s.sensor_pose.y);
      local.addScan(s);
      local.update();
      std::printf("{\"kind\": \"update\", \"costmap\": \"local %gx%g m\", \"seconds\": %.6f}\n",
                  window, window, seconds(t));
    }
  }
  for (const LaserScan& s : scans) {
    const auto t = std::chrono::steady_clock::now();
    global.addScan(s);
    global.update();
    std::printf("{\"kind\": \"update\", \"costmap\": \"global %ux%u cells\", \"seconds\": %.6f}\n",
                global.costmap().width(), global.costmap().height(), seconds(t));
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: nav_bench planner|costmap MAP.yaml [--resolution R] [--pairs N] "
                 "[--updates N] [--seed S] [--costs FILE]\n";
    return 2;
  }
  const std::string mode = argv[1];
  double resolution = 0.0;
  int pairs = 200, updates = 100;
  unsigned seed = 1;
  std::string costs_file, pairs_file;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--resolution")
      resolution = std::stod(v);
    else if (a == "--pairs")
      pairs = std::stoi(v);
    else if (a == "--updates")
      updates = std::stoi(v);
    else if (a == "--seed")
      seed = static_cast<unsigned>(std::stoul(v));
    else if (a == "--costs")
      costs_file = v;
    else if (a == "--pairs-file")
      pairs_file = v;
    else {
      std::cerr << "nav_bench: unknown option " << a << "\n";
      return 2;
    }
  }
  try {
    OccupancyMap map = loadMap(argv[2]);
    if (resolution > 0.0) map = resampleMap(map, resolution);
    if (mode == "planner") return planner(map, pairs, seed, costs_file, pairs_file);
    if (mode == "costmap") return costmapBench(map, updates, seed);
    std::cerr << "nav_bench: unknown mode " << mode << "\n";
  } catch (const std::exception& e) {
    std::cerr << "nav_bench: " << e.what() << "\n";
  }
  return 2;
}
