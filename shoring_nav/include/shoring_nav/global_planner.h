// Global planner on a costmap: Dijkstra or A* over the 8-connected grid, with the cell cost of
// navfn/global_planner (neutral_cost + cost_factor * costmap cost; cells at or above lethal_cost
// are impassable, unknown cells passable when allow_unknown). An edge between neighbouring
// cells a and b costs step_length_cells * (w(a) + w(b)) / 2, so the path cost is the
// geometric cost integral (the same definition as scikit-image's MCP_Geometric).
// One planner object per thread: it reuses its search buffers between calls.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "shoring_nav/costmap.h"
#include "shoring_nav/geometry.h"

namespace shoring_nav {

struct GlobalPlannerParams {
  bool use_dijkstra = true;  // false: A* with the octile distance times neutral_cost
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
  double grid_cost = 0.0;       // cost of the grid path (edge costs as above)
  double length_m = 0.0;        // length of the returned (smoothed) path
  std::size_t expanded_cells = 0;
  bool found() const { return status == PlanStatus::kFound; }
};

class GlobalPlanner {
 public:
  explicit GlobalPlanner(const GlobalPlannerParams& params = {});
  const GlobalPlannerParams& params() const { return params_; }
  void setParams(const GlobalPlannerParams& params) { params_ = params; }

  // tolerance_m < 0 uses default_tolerance_m. With a tolerance, a goal cell that is blocked or
  // unreachable is replaced by the reachable cell nearest to it within the tolerance.
  PlanResult makePlan(const Costmap2D& costmap, const Pose2D& start, const Pose2D& goal,
                      double tolerance_m = -1.0);

  // The cost w of entering a cell (negative: impassable).
  double cellWeight(uint8_t cost) const;

 private:
  bool search(const Costmap2D& costmap, uint32_t start, uint32_t goal, bool to_goal_only);
  std::vector<uint32_t> extract(uint32_t goal) const;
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
};

}  // namespace shoring_nav
