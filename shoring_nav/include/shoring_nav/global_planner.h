// Global planner on a costmap: A* (the default) or Dijkstra over the 8-connected grid, with the
// cell cost of navfn/global_planner (neutral_cost + cost_factor * costmap cost; cells at or
// above lethal_cost are impassable, unknown cells passable when allow_unknown). An edge between
// neighbouring cells a and b costs step_length_cells * (w(a) + w(b)) / 2, so the path cost is
// the geometric cost integral (the same definition as scikit-image's MCP_Geometric).
//
// A*: octile distance times the cheapest cell weight (admissible and consistent), a monotone
// radix heap keyed on f quantized to neutral_cost / 256 (ties expanded newest first, which runs
// straight across open floor), g in float, improved cells reopened; the path is read back by
// descending g, so no parent array is written. Its cost exceeds the grid optimum by less than
// one quantum (0.2 for neutral_cost 50, against path costs of thousands). Dijkstra (binary heap,
// parent array) is kept as the reference the benchmark compares against.
// One planner object per thread: it reuses its search buffers between calls.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "shoring_nav/costmap.h"
#include "shoring_nav/geometry.h"

namespace shoring_nav {

struct GlobalPlannerParams {
  bool use_dijkstra = false;  // true: Dijkstra; false: A* (octile distance times neutral_cost)
  double neutral_cost = 50.0;
  double cost_factor = 3.0;
  uint8_t lethal_cost = costs::kInscribed;  // cells with cost >= this are impassable
  bool allow_unknown = true;
  double default_tolerance_m = 0.0;
  bool smooth_path = true;  // shortcut the grid path where that does not raise its cost
};

enum class PlanStatus {
  kFound,
  kStartOutsideMap,
  kGoalOutsideMap,
  kStartInObstacle,
  kGoalInObstacle,
  kGoalUnreachable,
};

const char* planStatusName(PlanStatus status);

struct PlanResult {
  PlanStatus status = PlanStatus::kGoalUnreachable;
  std::string reason;           // empty when found
  std::vector<Pose2D> poses;    // start ... goal, yaw along the path, the goal's yaw at the end
  std::vector<uint32_t> cells;  // the grid path (cell indices), before smoothing
  // The smoothed path's corners (start ... goal); poses samples the segments between them at
  // the costmap's resolution, one pose per cell step.
  std::vector<Point2> waypoints;
  double grid_cost = 0.0;  // cost of the grid path (edge costs as above)
  double length_m = 0.0;   // length of the returned (smoothed) path
  std::size_t expanded_cells = 0;
  // Cells looked at for a goal within the tolerance: at most the map's, whatever the tolerance.
  std::size_t tolerance_cells = 0;
  bool found() const { return status == PlanStatus::kFound; }
};

class GlobalPlanner {
 public:
  explicit GlobalPlanner(const GlobalPlannerParams& params = {});
  const GlobalPlannerParams& params() const { return params_; }
  void setParams(const GlobalPlannerParams& params) { params_ = params; }

  // tolerance_m < 0 uses default_tolerance_m. With a tolerance, a goal cell that is blocked or
  // unreachable is replaced by the reachable cell nearest to it within the tolerance. A
  // tolerance wider than the map (+inf included) searches the whole map, once.
  PlanResult makePlan(const Costmap2D& costmap, const Pose2D& start, const Pose2D& goal,
                      double tolerance_m = -1.0);

  // The cost w of entering a cell (negative: impassable).
  double cellWeight(uint8_t cost) const;

 private:
  bool search(const Costmap2D& costmap, uint32_t start, uint32_t goal, bool to_goal_only);
  bool searchAStar(const Costmap2D& costmap, uint32_t start, uint32_t goal);
  std::vector<uint32_t> extract(uint32_t goal) const;
  std::vector<uint32_t> descend(const Costmap2D& costmap, uint32_t start, uint32_t goal) const;
  std::vector<uint32_t> smooth(const Costmap2D& costmap, const std::vector<uint32_t>& cells) const;

  GlobalPlannerParams params_;
  float gValue(uint32_t i) const;

  float lut_[256];  // cell weight by cost, < 0 impassable
  const uint8_t* cost_ = nullptr;
  // Search buffers, valid for a cell only where stamp_ equals the current search number, so
  // that nothing has to be cleared between searches (bit 0 of the stamp marks closed cells).
  std::vector<float> g_;
  std::vector<uint32_t> parent_;
  std::vector<uint32_t> stamp_;
  uint32_t search_ = 0;
  std::size_t expanded_ = 0;
  // A* buffers: g and stamp side by side (one cache line per neighbour), and the radix heap.
  struct Node {
    float g;
    uint32_t stamp;  // search number << 1, bit 0 set while closed
  };
  std::vector<Node> nodes_;
  uint32_t astar_search_ = 0;
  bool last_astar_ = false;  // which buffers gValue reads
  struct HeapEntry {
    uint64_t key;
    uint32_t cell;
  };
  std::vector<HeapEntry> buckets_[65];
};

}  // namespace shoring_nav
