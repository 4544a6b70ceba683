#include "shoring_nav/costmap.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace shoring_nav {

Costmap2D::Costmap2D(unsigned width, unsigned height, double resolution_m, double origin_x_m,
                     double origin_y_m, uint8_t value)
    : width_(width),
      height_(height),
      resolution_(resolution_m),
      origin_x_(origin_x_m),
      origin_y_(origin_y_m),
      data_(std::size_t(width) * height, value) {}

bool Costmap2D::worldToMap(double wx, double wy, unsigned& mx, unsigned& my) const {
  if (wx < origin_x_ || wy < origin_y_) return false;
  const double fx = (wx - origin_x_) / resolution_, fy = (wy - origin_y_) / resolution_;
  if (fx >= width_ || fy >= height_) return false;
  mx = static_cast<unsigned>(fx);
  my = static_cast<unsigned>(fy);
  return true;
}

void Costmap2D::worldToMapNoBounds(double wx, double wy, int& mx, int& my) const {
  mx = static_cast<int>(std::floor((wx - origin_x_) / resolution_));
  my = static_cast<int>(std::floor((wy - origin_y_) / resolution_));
}

void Costmap2D::mapToWorld(unsigned mx, unsigned my, double& wx, double& wy) const {
  wx = origin_x_ + (mx + 0.5) * resolution_;
  wy = origin_y_ + (my + 0.5) * resolution_;
}

void Costmap2D::fill(uint8_t value) { std::fill(data_.begin(), data_.end(), value); }

void Costmap2D::shiftOrigin(double new_origin_x_m, double new_origin_y_m, uint8_t fill_value) {
  // Origins are whole cells apart: round, so that 2.5 / 0.05 = 49.999... still moves 50 cells.
  const int shift_x = static_cast<int>(std::lround((new_origin_x_m - origin_x_) / resolution_));
  const int shift_y = static_cast<int>(std::lround((new_origin_y_m - origin_y_) / resolution_));
  if (shift_x == 0 && shift_y == 0) return;
  std::vector<uint8_t> shifted(data_.size(), fill_value);
  for (int y = 0; y < static_cast<int>(height_); ++y) {
    const int sy = y + shift_y;
    if (sy < 0 || sy >= static_cast<int>(height_)) continue;
    for (int x = 0; x < static_cast<int>(width_); ++x) {
      const int sx = x + shift_x;
      if (sx < 0 || sx >= static_cast<int>(width_)) continue;
      shifted[std::size_t(y) * width_ + x] = data_[std::size_t(sy) * width_ + sx];
    }
  }
  data_.swap(shifted);
  origin_x_ += shift_x * resolution_;
  origin_y_ += shift_y * resolution_;
}

uint8_t inflatedCost(double distance_m, double inscribed_radius_m, double inflation_radius_m,
                     double cost_scaling_factor) {
  if (distance_m <= 0.0) return costs::kLethal;
  if (distance_m > inflation_radius_m + 1e-9) return costs::kFree;
  if (distance_m <= inscribed_radius_m) return costs::kInscribed;
  const double factor = std::exp(-cost_scaling_factor * (distance_m - inscribed_radius_m));
  return static_cast<uint8_t>((costs::kInscribed - 1) * factor);
}

int8_t costToOccupancy(uint8_t cost) {
  if (cost == costs::kFree) return 0;
  if (cost == costs::kInscribed) return 99;
  if (cost == costs::kLethal) return 100;
  if (cost == costs::kNoInformation) return -1;
  return static_cast<int8_t>(1 + (97 * (cost - 1)) / 251);
}

void validateCostmapParams(const CostmapParams& p) {
  auto check = [](const char* name, double value, double low, double high) {
    if (!(value >= low && value <= high)) {
      std::ostringstream text;
      text << "costmap: " << name << " is " << value << ": must be a finite number in [" << low
           << ", " << high << "]";
      throw std::invalid_argument(text.str());
    }
  };
  check("resolution_m", p.resolution_m, kMinResolutionM, kMaxResolutionM);
  if (p.rolling_window) {
    check("width_m", p.width_m, p.resolution_m, 1e4);
    check("height_m", p.height_m, p.resolution_m, 1e4);
    const double cells =
        std::round(p.width_m / p.resolution_m) * std::round(p.height_m / p.resolution_m);
    if (cells > double(kMaxMapCells)) {
      std::ostringstream text;
      text << "costmap: a rolling window of " << p.width_m << " x " << p.height_m << " m at "
           << p.resolution_m << " m is " << cells << " cells, more than " << kMaxMapCells;
      throw std::invalid_argument(text.str());
    }
  }
  check("obstacle_range_m", p.obstacle_range_m, 0.0, 1000.0);
  check("raytrace_range_m", p.raytrace_range_m, 0.0, 1000.0);
  check("inflation_radius_m", p.inflation_radius_m, 0.0, 100.0);
  if (p.inflation_radius_m / p.resolution_m > 1000.0) {
    std::ostringstream text;
    text << "costmap: inflation_radius_m " << p.inflation_radius_m << " is "
         << std::ceil(p.inflation_radius_m / p.resolution_m) << " cells of " << p.resolution_m
         << " m, more than 1000";
    throw std::invalid_argument(text.str());
  }
  check("cost_scaling_factor", p.cost_scaling_factor, 0.0, 1e4);
  check("lethal_threshold", p.lethal_threshold, 1, 255);
  if (p.footprint.size() < 3) {
    throw std::invalid_argument("costmap: footprint has " + std::to_string(p.footprint.size()) +
                                " points (at least 3)");
  }
  for (std::size_t i = 0; i < p.footprint.size(); ++i) {
    const Point2& q = p.footprint[i];
    if (!(std::abs(q.x) <= 50.0 && std::abs(q.y) <= 50.0)) {
      std::ostringstream text;
      text << "costmap: footprint point " << i << " (" << q.x << ", " << q.y
           << ") is not finite within 50 m of the robot's centre";
      throw std::invalid_argument(text.str());
    }
  }
}

LayeredCostmap::LayeredCostmap(const CostmapParams& params) : params_(params) {
  validateCostmapParams(params_);
  inscribed_radius_ = shoring_nav::inscribedRadius(params_.footprint);
  circumscribed_radius_ = shoring_nav::circumscribedRadius(params_.footprint);
  if (params_.inflation_radius_m < inscribed_radius_) {
    // costmap_2d warns about this too: cells within the inscribed radius would stay free.
    params_.inflation_radius_m = inscribed_radius_;
  }
  if (params_.rolling_window) {
    const unsigned w = static_cast<unsigned>(std::lround(params_.width_m / params_.resolution_m));
    const unsigned h = static_cast<unsigned>(std::lround(params_.height_m / params_.resolution_m));
    const uint8_t unknown = params_.track_unknown_space ? costs::kNoInformation : costs::kFree;
    master_ =
        Costmap2D(w, h, params_.resolution_m, -params_.width_m / 2, -params_.height_m / 2, unknown);
    base_ = master_;
    obstacles_ =
        Costmap2D(w, h, params_.resolution_m, master_.originX(), master_.originY(), costs::kFree);
  }
  const double res = params_.resolution_m;
  kernel_radius_cells_ = static_cast<int>(std::ceil(params_.inflation_radius_m / res));
  const int r = kernel_radius_cells_, side = 2 * r + 1;
  kernel_.assign(std::size_t(side) * side, costs::kFree);
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      kernel_[std::size_t(dy + r) * side + (dx + r)] =
          inflatedCost(std::hypot(dx, dy) * res, inscribed_radius_, params_.inflation_radius_m,
                       params_.cost_scaling_factor);
    }
  }
  markAllDirty();
}

uint8_t LayeredCostmap::interpretMapValue(int8_t value) const {
  if (value < 0) return params_.track_unknown_space ? costs::kNoInformation : costs::kFree;
  if (value >= params_.lethal_threshold) return costs::kLethal;
  if (params_.trinary_costmap) return costs::kFree;
  return static_cast<uint8_t>(
      std::lround(double(value) / params_.lethal_threshold * costs::kLethal));
}

void LayeredCostmap::setStaticMap(const OccupancyMap& map) {
  checkMap(map);
  static_map_ = map;
  has_static_ = true;
  static_costs_ = Costmap2D(map.width, map.height, map.resolution_m, map.origin_x_m, map.origin_y_m,
                            costs::kFree);
  for (std::size_t i = 0; i < map.data.size(); ++i) {
    static_costs_.data()[i] = interpretMapValue(map.data[i]);
  }
  if (!params_.rolling_window) {
    if (std::abs(map.resolution_m - params_.resolution_m) > 1e-9) {
      // The global costmap takes the map's resolution, as costmap_2d's static layer does.
      params_.resolution_m = map.resolution_m;
      CostmapParams p = params_;
      *this = LayeredCostmap(p);
      setStaticMap(map);
      return;
    }
    const uint8_t unknown = params_.track_unknown_space ? costs::kNoInformation : costs::kFree;
    master_ =
        Costmap2D(map.width, map.height, map.resolution_m, map.origin_x_m, map.origin_y_m, unknown);
    base_ = master_;
    obstacles_ = Costmap2D(map.width, map.height, map.resolution_m, map.origin_x_m, map.origin_y_m,
                           costs::kFree);
  }
  markAllDirty();
}

void LayeredCostmap::updateOrigin(double robot_x_m, double robot_y_m) {
  if (!params_.rolling_window) return;
  const double res = master_.resolution();
  const double ox = std::floor((robot_x_m - params_.width_m / 2) / res + 1e-6) * res;
  const double oy = std::floor((robot_y_m - params_.height_m / 2) / res + 1e-6) * res;
  if (std::abs(ox - master_.originX()) < res / 2 && std::abs(oy - master_.originY()) < res / 2) {
    return;
  }
  obstacles_.shiftOrigin(ox, oy, costs::kFree);
  const uint8_t unknown = params_.track_unknown_space ? costs::kNoInformation : costs::kFree;
  // Rebuild the master at the new origin exactly where obstacles_ now is.
  master_ = Costmap2D(master_.width(), master_.height(), res, obstacles_.originX(),
                      obstacles_.originY(), unknown);
  base_ = master_;
  markAllDirty();
}

void LayeredCostmap::markDirty(int x0, int y0, int x1, int y1) {
  x0 = std::max(0, x0);
  y0 = std::max(0, y0);
  x1 = std::min<int>(master_.width(), x1);
  y1 = std::min<int>(master_.height(), y1);
  if (x0 >= x1 || y0 >= y1) return;
  if (!dirty_) {
    dirty_ = true;
    dirty_x0_ = x0, dirty_y0_ = y0, dirty_x1_ = x1, dirty_y1_ = y1;
    return;
  }
  dirty_x0_ = std::min(dirty_x0_, x0);
  dirty_y0_ = std::min(dirty_y0_, y0);
  dirty_x1_ = std::max(dirty_x1_, x1);
  dirty_y1_ = std::max(dirty_y1_, y1);
}

void LayeredCostmap::markAllDirty() {
  dirty_ = false;
  markDirty(0, 0, master_.width(), master_.height());
  dirty_ = true;
  if (master_.width() == 0) dirty_ = false;
}

void LayeredCostmap::addScan(const LaserScan& scan) {
  ScanUse use;
  use.obstacle_range_m = params_.obstacle_range_m;
  use.raytrace_range_m = params_.raytrace_range_m;
  addScan(scan, use);
}

void LayeredCostmap::addScan(const LaserScan& scan, const ScanUse& use) {
  if (!params_.use_obstacle_layer || obstacles_.width() == 0) return;
  const Costmap2D& grid = obstacles_;
  int sx, sy;
  grid.worldToMapNoBounds(scan.sensor_pose.x, scan.sensor_pose.y, sx, sy);
  const int w = static_cast<int>(grid.width()), h = static_cast<int>(grid.height());
  auto inside = [w, h](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h; };
  int bx0 = sx, by0 = sy, bx1 = sx + 1, by1 = sy + 1;
  std::vector<std::pair<int, int>> marks;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (std::isnan(r) || r < scan.range_min_m || (std::isinf(r) && !use.inf_is_valid)) continue;
    const bool max_reading = std::isinf(r) || r >= scan.range_max_m;
    const double angle = scan.sensor_pose.yaw + scan.angle_min_rad + i * scan.angle_increment_rad;
    const double c = std::cos(angle), s = std::sin(angle);
    const double reach = max_reading ? std::min(scan.range_max_m, use.raytrace_range_m)
                                     : std::min(r, use.raytrace_range_m);
    int ex, ey;
    grid.worldToMapNoBounds(scan.sensor_pose.x + c * reach, scan.sensor_pose.y + s * reach, ex, ey);
    const bool marks_end = use.marking && !max_reading && r <= use.obstacle_range_m;
    int hx, hy;
    grid.worldToMapNoBounds(scan.sensor_pose.x + c * r, scan.sensor_pose.y + s * r, hx, hy);
    // Clear every cell on the ray but the endpoint of a reading that hits something.
    if (use.clearing)
      traceLine(sx, sy, ex, ey, [&](int x, int y) {
        if (!inside(x, y)) return !inside(sx, sy);  // left the grid: the rest stays outside
        if (!max_reading && x == hx && y == hy) return false;
        obstacles_.setCost(x, y, costs::kFree);
        bx0 = std::min(bx0, x), by0 = std::min(by0, y);
        bx1 = std::max(bx1, x + 1), by1 = std::max(by1, y + 1);
        return true;
      });
    if (marks_end && inside(hx, hy)) marks.emplace_back(hx, hy);
  }
  for (const auto& m : marks) {
    obstacles_.setCost(m.first, m.second, costs::kLethal);
    bx0 = std::min(bx0, m.first), by0 = std::min(by0, m.second);
    bx1 = std::max(bx1, m.first + 1), by1 = std::max(by1, m.second + 1);
  }
  markDirty(bx0, by0, bx1, by1);
}

namespace {
// Cell bounds [x0, x1) x [y0, y1) of a box.
void objectBounds(const Costmap2D& grid, const KnownObject& o, int& x0, int& y0, int& x1, int& y1) {
  const double r = 0.5 * std::hypot(o.size_x_m, o.size_y_m) + grid.resolution();
  grid.worldToMapNoBounds(o.pose.x - r, o.pose.y - r, x0, y0);
  grid.worldToMapNoBounds(o.pose.x + r, o.pose.y + r, x1, y1);
  x1 += 1;
  y1 += 1;
}

Polygon objectPolygon(const KnownObject& o) {
  const double hx = o.size_x_m / 2, hy = o.size_y_m / 2;
  return transformFootprint({{hx, hy}, {-hx, hy}, {-hx, -hy}, {hx, -hy}}, o.pose);
}
}  // namespace

void LayeredCostmap::setKnownObjects(const std::vector<KnownObject>& objects) {
  const std::vector<KnownObject>* lists[] = {&objects_, &objects};
  for (const auto* list : lists) {
    for (const KnownObject& o : *list) {
      int x0, y0, x1, y1;
      objectBounds(master_, o, x0, y0, x1, y1);
      markDirty(x0, y0, x1, y1);
    }
  }
  objects_ = objects;
}

void LayeredCostmap::clearObstaclesOutside(double robot_x_m, double robot_y_m,
                                           double reset_distance_m) {
  const double half = reset_distance_m / 2;
  for (unsigned y = 0; y < obstacles_.height(); ++y) {
    for (unsigned x = 0; x < obstacles_.width(); ++x) {
      double wx, wy;
      obstacles_.mapToWorld(x, y, wx, wy);
      if (std::abs(wx - robot_x_m) > half || std::abs(wy - robot_y_m) > half) {
        obstacles_.setCost(x, y, costs::kFree);
      }
    }
  }
  markAllDirty();
}

void LayeredCostmap::clearAllObstacles() {
  obstacles_.fill(costs::kFree);
  markAllDirty();
}

uint8_t LayeredCostmap::staticCostAt(unsigned mx, unsigned my) const {
  const uint8_t unknown = params_.track_unknown_space ? costs::kNoInformation : costs::kFree;
  if (!has_static_ || !params_.use_static_layer) return unknown;
  if (!params_.rolling_window) return static_costs_.cost(mx, my);
  double wx, wy;
  master_.mapToWorld(mx, my, wx, wy);
  unsigned sx, sy;
  if (!static_costs_.worldToMap(wx, wy, sx, sy)) return unknown;
  return static_costs_.cost(sx, sy);
}

void LayeredCostmap::rasterizeObjects(int x0, int y0, int x1, int y1) {
  for (const KnownObject& o : objects_) {
    int ox0, oy0, ox1, oy1;
    objectBounds(base_, o, ox0, oy0, ox1, oy1);
    ox0 = std::max(ox0, x0), oy0 = std::max(oy0, y0);
    ox1 = std::min(ox1, x1), oy1 = std::min(oy1, y1);
    const Polygon polygon = objectPolygon(o);
    for (int y = oy0; y < oy1; ++y) {
      for (int x = ox0; x < ox1; ++x) {
        double wx, wy;
        base_.mapToWorld(x, y, wx, wy);
        if (pointInPolygon(polygon, {wx, wy})) base_.setCost(x, y, costs::kLethal);
      }
    }
    // Edges too, so that boxes thinner than a cell still block.
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      int ax, ay, bx, by;
      base_.worldToMapNoBounds(polygon[k].x, polygon[k].y, ax, ay);
      base_.worldToMapNoBounds(polygon[(k + 1) % 4].x, polygon[(k + 1) % 4].y, bx, by);
      traceLine(ax, ay, bx, by, [&](int x, int y) {
        if (x >= x0 && y >= y0 && x < x1 && y < y1) base_.setCost(x, y, costs::kLethal);
        return true;
      });
    }
  }
}

void LayeredCostmap::inflate(int x0, int y0, int x1, int y1) {
  const int r = kernel_radius_cells_, side = 2 * r + 1;
  const int w = static_cast<int>(base_.width()), h = static_cast<int>(base_.height());
  const int ex0 = std::max(0, x0 - r), ey0 = std::max(0, y0 - r);
  const int ex1 = std::min(w, x1 + r), ey1 = std::min(h, y1 + r);
  const int dw = x1 - x0;
  std::vector<uint8_t> inflation(std::size_t(dw) * (y1 - y0), costs::kFree);
  const uint8_t* base = base_.data().data();
  for (int y = ey0; y < ey1; ++y) {
    for (int x = ex0; x < ex1; ++x) {
      if (base[std::size_t(y) * w + x] != costs::kLethal) continue;
      // Only lethal cells next to a non-lethal one can be the nearest obstacle of a cell.
      const bool boundary = (x > 0 && base[std::size_t(y) * w + x - 1] != costs::kLethal) ||
                            (x + 1 < w && base[std::size_t(y) * w + x + 1] != costs::kLethal) ||
                            (y > 0 && base[std::size_t(y - 1) * w + x] != costs::kLethal) ||
                            (y + 1 < h && base[std::size_t(y + 1) * w + x] != costs::kLethal);
      if (!boundary) continue;
      const int kx0 = std::max(x0, x - r), kx1 = std::min(x1, x + r + 1);
      const int ky0 = std::max(y0, y - r), ky1 = std::min(y1, y + r + 1);
      for (int ty = ky0; ty < ky1; ++ty) {
        const uint8_t* krow = &kernel_[std::size_t(ty - y + r) * side + (kx0 - x + r)];
        uint8_t* out = &inflation[std::size_t(ty - y0) * dw + (kx0 - x0)];
        for (int tx = kx0; tx < kx1; ++tx, ++krow, ++out) *out = std::max(*out, *krow);
      }
    }
  }
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const uint8_t c = inflation[std::size_t(y - y0) * dw + (x - x0)];
      uint8_t& m = master_.data()[std::size_t(y) * w + x];
      if (m == costs::kNoInformation) {
        if (params_.inflate_unknown ? c > costs::kFree : c >= costs::kInscribed) m = c;
      } else {
        m = std::max(m, c);
      }
    }
  }
}

void LayeredCostmap::update() {
  if (!dirty_ || master_.width() == 0) return;
  dirty_ = false;
  const int r = params_.use_inflation_layer ? kernel_radius_cells_ : 0;
  const int w = static_cast<int>(master_.width()), h = static_cast<int>(master_.height());
  // A change inflates up to r cells around it, and those cells see sources up to r farther.
  const int x0 = std::max(0, dirty_x0_ - r), y0 = std::max(0, dirty_y0_ - r);
  const int x1 = std::min(w, dirty_x1_ + r), y1 = std::min(h, dirty_y1_ + r);
  const int ex0 = std::max(0, x0 - r), ey0 = std::max(0, y0 - r);
  const int ex1 = std::min(w, x1 + r), ey1 = std::min(h, y1 + r);
  for (int y = ey0; y < ey1; ++y) {
    for (int x = ex0; x < ex1; ++x) {
      uint8_t c = staticCostAt(x, y);
      if (params_.use_obstacle_layer) {
        const uint8_t o = obstacles_.cost(x, y);
        if (o == costs::kLethal) c = costs::kLethal;
      }
      base_.setCost(x, y, c);
    }
  }
  rasterizeObjects(ex0, ey0, ex1, ey1);
  for (int y = y0; y < y1; ++y) {
    std::copy(base_.data().begin() + std::size_t(y) * w + x0,
              base_.data().begin() + std::size_t(y) * w + x1,
              master_.data().begin() + std::size_t(y) * w + x0);
  }
  if (params_.use_inflation_layer) inflate(x0, y0, x1, y1);
}

}  // namespace shoring_nav
