// A layered costmap with costmap_2d's cost values: static layer (from the map), obstacle layer
// (laser scans, marking and clearing by ray tracing), known-objects layer (boxes such as blocks,
// the tower and the pole) and inflation layer. Global (map-sized) or rolling window (local).
// Not thread-safe: callers serialise access (the move_base node holds one mutex per costmap).
#pragma once

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "shoring_nav/geometry.h"
#include "shoring_nav/laser_scan.h"
#include "shoring_nav/map.h"

namespace shoring_nav {

namespace costs {
constexpr uint8_t kFree = 0;
constexpr uint8_t kInscribed = 253;
constexpr uint8_t kLethal = 254;
constexpr uint8_t kNoInformation = 255;
}  // namespace costs

// A grid of costs; cell (0, 0) has its lower-left corner at the origin.
class Costmap2D {
 public:
  Costmap2D() = default;
  Costmap2D(unsigned width, unsigned height, double resolution_m, double origin_x_m,
            double origin_y_m, uint8_t value = costs::kFree);

  unsigned width() const { return width_; }
  unsigned height() const { return height_; }
  double resolution() const { return resolution_; }
  double originX() const { return origin_x_; }
  double originY() const { return origin_y_; }
  std::size_t index(unsigned mx, unsigned my) const { return std::size_t(my) * width_ + mx; }
  uint8_t cost(unsigned mx, unsigned my) const { return data_[index(mx, my)]; }
  void setCost(unsigned mx, unsigned my, uint8_t value) { data_[index(mx, my)] = value; }
  bool worldToMap(double wx, double wy, unsigned& mx, unsigned& my) const;
  // Cell coordinates without the bounds check (may be negative or beyond the grid).
  void worldToMapNoBounds(double wx, double wy, int& mx, int& my) const;
  void mapToWorld(unsigned mx, unsigned my, double& wx, double& wy) const;  // cell centre
  const std::vector<uint8_t>& data() const { return data_; }
  std::vector<uint8_t>& data() { return data_; }
  void fill(uint8_t value);
  // Moves the origin (snapped to whole cells), keeping the cells that stay inside.
  void shiftOrigin(double new_origin_x_m, double new_origin_y_m, uint8_t fill_value);

 private:
  unsigned width_ = 0;
  unsigned height_ = 0;
  double resolution_ = 0.05;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  std::vector<uint8_t> data_;
};

// Calls visit(mx, my) for each cell on the line between two cells (Bresenham), both included;
// stops early when visit returns false.
template <typename Visit>
void traceLine(int x0, int y0, int x1, int y1, Visit&& visit) {
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  while (true) {
    if (!visit(x0, y0)) return;
    if (x0 == x1 && y0 == y1) return;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

// The cost of the cell at a given distance from the nearest lethal cell, as costmap_2d's
// InflationLayer::computeCost: 254 at 0, 253 within the inscribed radius, beyond it
// 252 * exp(-cost_scaling_factor * (d - inscribed_radius)), and 0 beyond the inflation radius.
uint8_t inflatedCost(double distance_m, double inscribed_radius_m, double inflation_radius_m,
                     double cost_scaling_factor);

// How one observation source feeds the obstacle layer (costmap_2d's per-source parameters).
struct ScanUse {
  bool marking = true;
  bool clearing = true;
  double obstacle_range_m = 2.5;  // endpoints farther than this do not mark
  double raytrace_range_m = 3.0;  // rays clear up to this far
  bool inf_is_valid = true;       // +inf readings clear up to raytrace_range; false: dropped
};

struct KnownObject {
  std::string id;
  Pose2D pose;  // centre of the box, in the costmap's frame
  double size_x_m = 0.0;
  double size_y_m = 0.0;
};

struct CostmapParams {
  // Rolling window (local costmap): a width_m x height_m window centred on the robot.
  bool rolling_window = false;
  double width_m = 3.0;
  double height_m = 3.0;
  double resolution_m = 0.05;
  bool use_static_layer = true;
  bool track_unknown_space = false;  // unknown map cells stay NO_INFORMATION, else free
  int lethal_threshold = 100;        // map values >= this are lethal
  bool trinary_costmap = true;       // map values below lethal_threshold become free
  // Obstacle layer.
  bool use_obstacle_layer = true;
  double obstacle_range_m = 2.5;
  double raytrace_range_m = 3.0;
  // Inflation layer.
  bool use_inflation_layer = true;
  double inflation_radius_m = 0.55;
  double cost_scaling_factor = 10.0;
  bool inflate_unknown = false;
  Polygon footprint = circleFootprint(0.3);
};

// std::invalid_argument naming the field ("costmap: inflation_radius_m is nan: ...") unless
// every number is finite and in range: resolution in [1e-3, 100] m, a rolling window of at
// most kMaxMapCells cells, ranges in [0, 1000] m, inflation radius in [0, 100] m and at most
// 1000 cells, cost scaling factor in [0, 1e4], lethal threshold 1..255, a footprint of at least
// 3 finite points within 50 m of the centre.
void validateCostmapParams(const CostmapParams& params);

class LayeredCostmap {
 public:
  // Validates the parameters first (validateCostmapParams).
  explicit LayeredCostmap(const CostmapParams& params);

  const CostmapParams& params() const { return params_; }
  const Costmap2D& costmap() const { return master_; }
  double inscribedRadius() const { return inscribed_radius_; }
  double circumscribedRadius() const { return circumscribed_radius_; }

  // Static layer source; a global costmap takes the map's size, resolution and origin.
  void setStaticMap(const OccupancyMap& map);
  // Rolling window: centres the window on the robot (no-op for a global costmap).
  void updateOrigin(double robot_x_m, double robot_y_m);
  // Obstacle layer: clears along every ray, then marks the endpoints of valid readings, with
  // the layer's obstacle_range and raytrace_range; the second form with a source's own use.
  void addScan(const LaserScan& scan);
  void addScan(const LaserScan& scan, const ScanUse& use);
  // Known-objects layer: the full set of boxes (replaces the previous set).
  void setKnownObjects(const std::vector<KnownObject>& objects);
  // Recovery: clears obstacle-layer cells farther than reset_distance_m / 2 from the robot
  // (outside the square, as costmap_2d's ClearCostmapRecovery does).
  void clearObstaclesOutside(double robot_x_m, double robot_y_m, double reset_distance_m);
  void clearAllObstacles();
  // Recomputes the master grid (the region touched since the last update).
  void update();

 private:
  void markDirty(int x0, int y0, int x1, int y1);
  void markAllDirty();
  uint8_t staticCostAt(unsigned mx, unsigned my) const;
  uint8_t interpretMapValue(int8_t value) const;
  void rasterizeObjects(int x0, int y0, int x1, int y1);
  void inflate(int x0, int y0, int x1, int y1);

  CostmapParams params_;
  double inscribed_radius_ = 0.0;
  double circumscribed_radius_ = 0.0;
  Costmap2D master_;
  Costmap2D base_;       // static + obstacle + known objects, before inflation
  Costmap2D obstacles_;  // obstacle layer (free where not marked)
  OccupancyMap static_map_;
  Costmap2D static_costs_;  // the static map in costs
  bool has_static_ = false;
  std::vector<KnownObject> objects_;
  std::vector<uint8_t> kernel_;  // inflation cost by (dx, dy) offset, (2r+1)^2
  int kernel_radius_cells_ = 0;
  bool dirty_ = true;
  int dirty_x0_ = 0, dirty_y0_ = 0, dirty_x1_ = 0, dirty_y1_ = 0;  // [x0, x1) x [y0, y1)
};

// The OccupancyGrid rendering of costs that costmap_2d_ros publishes (0..100, -1 unknown).
int8_t costToOccupancy(uint8_t cost);

}  // namespace shoring_nav
