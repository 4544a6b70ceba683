#include "shoring_nav/global_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>

namespace shoring_nav {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr uint32_t kNoParent = std::numeric_limits<uint32_t>::max();
constexpr double kSqrt2 = 1.4142135623730951;

std::string formatPose(const Pose2D& p) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << "(" << p.x << ", " << p.y << ")";
  return s.str();
}
}  // namespace

const char* planStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::kFound:
      return "found";
    case PlanStatus::kStartOutsideMap:
      return "start_outside_map";
    case PlanStatus::kGoalOutsideMap:
      return "goal_outside_map";
    case PlanStatus::kStartInObstacle:
      return "start_in_obstacle";
    case PlanStatus::kGoalInObstacle:
      return "goal_in_obstacle";
    case PlanStatus::kGoalUnreachable:
      return "goal_unreachable";
  }
  return "unknown";
}

GlobalPlanner::GlobalPlanner(const GlobalPlannerParams& params) : params_(params) {}

double GlobalPlanner::cellWeight(uint8_t cost) const {
  if (cost == costs::kNoInformation) {
    return params_.allow_unknown ? params_.neutral_cost + params_.cost_factor * cost : -1.0;
  }
  if (cost >= params_.lethal_cost) return -1.0;
  return params_.neutral_cost + params_.cost_factor * cost;
}

float GlobalPlanner::gValue(uint32_t i) const {
  if (last_astar_) return (nodes_[i].stamp >> 1) == astar_search_ ? nodes_[i].g : kInf;
  return (stamp_[i] >> 1) == search_ ? g_[i] : kInf;
}

bool GlobalPlanner::searchAStar(const Costmap2D& costmap, uint32_t start, uint32_t goal) {
  const int w = static_cast<int>(costmap.width()), h = static_cast<int>(costmap.height());
  const std::size_t n = std::size_t(w) * h;
  if (nodes_.size() != n || astar_search_ >= (1u << 30)) {
    nodes_.assign(n, Node{kInf, 0});
    astar_search_ = 0;
  }
  ++astar_search_;
  last_astar_ = true;
  const uint32_t open_stamp = astar_search_ << 1, closed_stamp = open_stamp | 1u;
  expanded_ = 0;
  // Half weights: an edge of length len between a and b costs len * (hw(a) + hw(b)).
  float half[256];
  float min_weight = kInf;
  for (int c = 0; c < 256; ++c) {
    half[c] = lut_[c] < 0.0f ? -1.0f : 0.5f * lut_[c];
    if (lut_[c] >= 0.0f) min_weight = std::min(min_weight, lut_[c]);
  }
  // Octile distance in cells times the cheapest weight: never more than the cost to go, and
  // consistent (it drops by at most the cheapest cost of a step).
  const float hs = min_weight, hd = min_weight * float(kSqrt2);
  const int gx = goal % w, gy = goal / w;
  auto heuristic = [&](int x, int y) -> float {
    const int dx = std::abs(x - gx), dy = std::abs(y - gy);
    return dx < dy ? hd * dx + hs * (dy - dx) : hd * dy + hs * (dx - dy);
  };
  // Keys: f in quanta of neutral_cost / 256 (at least 1/256 of the cheapest weight).
  const double quantum = std::max(1e-6, double(min_weight) / 256.0);
  const double inv_quantum = 1.0 / quantum;
  for (auto& b : buckets_) b.clear();
  uint64_t last = 0;
  std::size_t size = 0;
  auto bucketOf = [](uint64_t x) { return x == 0 ? 0 : 64 - __builtin_clzll(x); };
  auto push = [&](float f, uint32_t cell) {
    uint64_t key = static_cast<uint64_t>(double(f) * inv_quantum);
    if (key < last) key = last;  // float rounding; the order is kept to within one quantum
    buckets_[bucketOf(key ^ last)].push_back({key, cell});
    ++size;
  };
  const uint8_t* cost = cost_;
  nodes_[start] = {0.0f, open_stamp};
  push(heuristic(start % w, start / w), start);
  const int off[8] = {1, -1, w, -w, w + 1, w - 1, -w + 1, -w - 1};
  static const int kDx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
  static const int kDy[8] = {0, 0, 1, -1, 1, 1, -1, -1};
  static const float kLen[8] = {
      1, 1, 1, 1, float(kSqrt2), float(kSqrt2), float(kSqrt2), float(kSqrt2)};
  Node* nodes = nodes_.data();
  while (size > 0) {
    if (buckets_[0].empty()) {
      int b = 1;
      while (buckets_[b].empty()) ++b;
      uint64_t lowest = buckets_[b].front().key;
      for (const HeapEntry& e : buckets_[b]) lowest = std::min(lowest, e.key);
      last = lowest;
      for (const HeapEntry& e : buckets_[b]) buckets_[bucketOf(e.key ^ last)].push_back(e);
      buckets_[b].clear();
    }
    const uint32_t i = buckets_[0].back().cell;
    buckets_[0].pop_back();
    --size;
    Node& ni = nodes[i];
    if (ni.stamp == closed_stamp) continue;  // an older entry of a cell expanded already
    ni.stamp = closed_stamp;
    ++expanded_;
    if (i == goal) return true;
    const int x = i % w, y = i / w;
    const float gi = ni.g, hwi = half[cost[i]];
    const bool border = x == 0 || y == 0 || x == w - 1 || y == h - 1;
    for (int k = 0; k < 8; ++k) {
      if (border) {
        const int nx = x + kDx[k], ny = y + kDy[k];
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      }
      const uint32_t j = i + off[k];
      const float hwj = half[cost[j]];
      if (hwj < 0.0f) continue;
      const float ng = gi + kLen[k] * (hwi + hwj);
      Node& nj = nodes[j];
      if ((nj.stamp >> 1) != astar_search_ || ng < nj.g) {
        nj.g = ng;
        nj.stamp = open_stamp;  // (re)opened
        push(ng + heuristic(x + kDx[k], y + kDy[k]), j);
      }
    }
  }
  return false;
}

std::vector<uint32_t> GlobalPlanner::descend(const Costmap2D& costmap, uint32_t start,
                                             uint32_t goal) const {
  // From the goal, step to the neighbour through which g is least: each step lowers g by at
  // least the cheapest edge, so this ends at the start (g = 0) on a path of the search's cost.
  const int w = static_cast<int>(costmap.width()), h = static_cast<int>(costmap.height());
  std::vector<uint32_t> cells{goal};
  uint32_t i = goal;
  while (i != start && cells.size() <= std::size_t(w) * h) {
    const int x = i % w, y = i / w;
    const float wi = lut_[cost_[i]];
    float best = kInf;
    uint32_t next = i;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if ((!dx && !dy) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const uint32_t j = uint32_t(ny) * w + nx;
        const float wj = lut_[cost_[j]];
        const float gj = gValue(j);
        if (wj < 0.0f || gj == kInf) continue;
        const float through = gj + ((dx && dy) ? float(kSqrt2) : 1.0f) * 0.5f * (wi + wj);
        if (through < best) best = through, next = j;
      }
    }
    if (next == i || gValue(next) >= gValue(i)) break;  // cannot happen for a searched cell
    cells.push_back(next);
    i = next;
  }
  std::reverse(cells.begin(), cells.end());
  return cells;
}

bool GlobalPlanner::search(const Costmap2D& costmap, uint32_t start, uint32_t goal,
                           bool to_goal_only) {
  const int w = static_cast<int>(costmap.width()), h = static_cast<int>(costmap.height());
  const std::size_t n = std::size_t(w) * h;
  if (g_.size() != n || search_ >= (1u << 30)) {
    g_.assign(n, kInf);
    parent_.assign(n, kNoParent);
    stamp_.assign(n, 0);
    search_ = 0;
  }
  ++search_;
  last_astar_ = false;
  const uint32_t open_stamp = search_ << 1, closed_stamp = open_stamp | 1u;
  expanded_ = 0;
  using Entry = std::pair<float, uint32_t>;
  std::vector<Entry> heap_storage;
  heap_storage.reserve(1 << 16);
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open(std::greater<Entry>(),
                                                                           std::move(heap_storage));
  g_[start] = 0.0f;
  parent_[start] = kNoParent;
  stamp_[start] = open_stamp;
  open.push({0.0f, start});
  static const int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static const int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  static const float kLen[8] = {
      1, 1, 1, 1, float(kSqrt2), float(kSqrt2), float(kSqrt2), float(kSqrt2)};
  const uint8_t* cost = cost_;
  while (!open.empty()) {
    const uint32_t i = open.top().second;
    open.pop();
    if (stamp_[i] == closed_stamp) continue;
    stamp_[i] = closed_stamp;
    ++expanded_;
    if (to_goal_only && i == goal) return true;
    const int x = i % w, y = i / w;
    const float gi = g_[i], wi = lut_[cost[i]];
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      const uint32_t j = uint32_t(ny) * w + nx;
      const float wj = lut_[cost[j]];
      if (wj < 0.0f || stamp_[j] == closed_stamp) continue;
      const float ng = gi + kLen[k] * 0.5f * (wi + wj);
      if (stamp_[j] != open_stamp || ng < g_[j]) {
        stamp_[j] = open_stamp;
        g_[j] = ng;
        parent_[j] = i;
        open.push({ng, j});
      }
    }
  }
  return !to_goal_only;
}

std::vector<uint32_t> GlobalPlanner::extract(uint32_t goal) const {
  std::vector<uint32_t> cells;
  for (uint32_t i = goal; i != kNoParent; i = parent_[i]) cells.push_back(i);
  std::reverse(cells.begin(), cells.end());
  return cells;
}

std::vector<uint32_t> GlobalPlanner::smooth(const Costmap2D& costmap,
                                            const std::vector<uint32_t>& cells) const {
  // Greedy shortcutting: from an anchor, extend the straight segment as long as its cost
  // (cell weights sampled along the line) does not exceed the grid path's cost between the
  // same cells (g difference), so smoothing never makes the path more expensive.
  if (cells.size() < 3) return cells;
  const int w = static_cast<int>(costmap.width());
  auto lineCost = [&](uint32_t a, uint32_t b, double& cost) {
    const int ax = a % w, ay = a / w, bx = b % w, by = b / w;
    const double len = std::hypot(bx - ax, by - ay);
    const int steps = std::max(1, static_cast<int>(std::ceil(len * 2)));
    double sum = 0.0;
    for (int s = 0; s <= steps; ++s) {
      const double t = double(s) / steps;
      const int x = static_cast<int>(std::lround(ax + t * (bx - ax)));
      const int y = static_cast<int>(std::lround(ay + t * (by - ay)));
      const float wc = lut_[cost_[std::size_t(y) * w + x]];
      if (wc < 0.0f) return false;
      sum += (s == 0 || s == steps) ? 0.5 * wc : wc;
    }
    cost = sum * len / steps;
    return true;
  };
  std::vector<uint32_t> out{cells.front()};
  std::size_t anchor = 0;
  while (anchor + 1 < cells.size()) {
    std::size_t best = anchor + 1;
    for (std::size_t j = anchor + 2; j < cells.size(); ++j) {
      double cost = 0.0;
      const double grid_cost = gValue(cells[j]) - gValue(cells[anchor]);
      if (!lineCost(cells[anchor], cells[j], cost) || cost > grid_cost + 1e-3) break;
      best = j;
    }
    out.push_back(cells[best]);
    anchor = best;
  }
  return out;
}

PlanResult GlobalPlanner::makePlan(const Costmap2D& costmap, const Pose2D& start,
                                   const Pose2D& goal, double tolerance_m) {
  PlanResult result;
  if (tolerance_m < 0.0) tolerance_m = params_.default_tolerance_m;
  unsigned sx, sy, gx, gy;
  if (!costmap.worldToMap(start.x, start.y, sx, sy)) {
    result.status = PlanStatus::kStartOutsideMap;
    result.reason = "start " + formatPose(start) + " is outside the costmap";
    return result;
  }
  if (!costmap.worldToMap(goal.x, goal.y, gx, gy)) {
    result.status = PlanStatus::kGoalOutsideMap;
    result.reason = "goal " + formatPose(goal) + " is outside the costmap";
    return result;
  }
  for (int c = 0; c < 256; ++c) lut_[c] = static_cast<float>(cellWeight(static_cast<uint8_t>(c)));
  cost_ = costmap.data().data();
  const uint32_t start_cell = costmap.index(sx, sy), goal_cell = costmap.index(gx, gy);
  if (lut_[cost_[start_cell]] < 0.0f) {
    result.status = PlanStatus::kStartInObstacle;
    std::ostringstream s;
    s << "start " << formatPose(start) << " is in an obstacle (cost "
      << int(costmap.data()[start_cell]) << ")";
    result.reason = s.str();
    return result;
  }
  // Goal cells within the tolerance, nearest first.
  std::vector<uint32_t> candidates;
  const bool goal_free = lut_[cost_[goal_cell]] >= 0.0f;
  if (goal_free) candidates.push_back(goal_cell);
  if (tolerance_m > 0.0) {
    // The window is clipped to the map before it is walked, so a tolerance wider than the map
    // (up to +inf) visits every cell once and never more; the radius in cells is bounded
    // before the cast so that it cannot overflow.
    const double r_cells = std::ceil(tolerance_m / costmap.resolution());
    const long r = static_cast<long>(
        std::min(r_cells, static_cast<double>(std::max(costmap.width(), costmap.height()))));
    const long x0 = std::max(0L, long(gx) - r),
               x1 = std::min(long(costmap.width()) - 1, long(gx) + r);
    const long y0 = std::max(0L, long(gy) - r),
               y1 = std::min(long(costmap.height()) - 1, long(gy) + r);
    std::vector<std::pair<double, uint32_t>> near;
    for (long y = y0; y <= y1; ++y) {
      for (long x = x0; x <= x1; ++x) {
        ++result.tolerance_cells;
        double wx, wy;
        costmap.mapToWorld(x, y, wx, wy);
        const double d = std::hypot(wx - goal.x, wy - goal.y);
        const uint32_t i = costmap.index(x, y);
        if (d <= tolerance_m && i != goal_cell && lut_[cost_[i]] >= 0.0f) near.push_back({d, i});
      }
    }
    std::sort(near.begin(), near.end());
    for (const auto& c : near) candidates.push_back(c.second);
  }
  if (candidates.empty()) {
    result.status = PlanStatus::kGoalInObstacle;
    std::ostringstream s;
    s << "goal " << formatPose(goal) << " is in an obstacle (cost "
      << int(costmap.data()[goal_cell]) << ")";
    if (tolerance_m > 0.0)
      s << " and no free cell lies within the tolerance of " << tolerance_m << " m";
    result.reason = s.str();
    return result;
  }
  uint32_t reached = kNoParent;
  const bool astar = !params_.use_dijkstra;
  if (goal_free && (astar ? searchAStar(costmap, start_cell, goal_cell)
                          : search(costmap, start_cell, goal_cell, true))) {
    reached = goal_cell;
  } else if (candidates.size() > 1 || !goal_free) {
    search(costmap, start_cell, 0, false);  // full Dijkstra, then the nearest reached candidate
    for (uint32_t c : candidates) {
      if (gValue(c) < kInf) {
        reached = c;
        break;
      }
    }
  }
  result.expanded_cells = expanded_;
  if (reached == kNoParent) {
    result.status = PlanStatus::kGoalUnreachable;
    result.reason = "goal " + formatPose(goal) + " is unreachable from start " + formatPose(start) +
                    ": no free path in the costmap";
    return result;
  }
  result.status = PlanStatus::kFound;
  result.cells = last_astar_ ? descend(costmap, start_cell, reached) : extract(reached);
  result.grid_cost = gValue(reached);
  const std::vector<uint32_t> cells =
      params_.smooth_path ? smooth(costmap, result.cells) : result.cells;
  // World poses: the real start, the cell centres in between, the real goal (or the cell that
  // replaced it), each facing the next one; the goal keeps its orientation.
  std::vector<Point2> points{{start.x, start.y}};
  for (std::size_t k = 1; k + 1 < cells.size(); ++k) {
    double wx, wy;
    costmap.mapToWorld(cells[k] % costmap.width(), cells[k] / costmap.width(), wx, wy);
    points.push_back({wx, wy});
  }
  if (reached == goal_cell) {
    points.push_back({goal.x, goal.y});
  } else {
    double wx, wy;
    costmap.mapToWorld(reached % costmap.width(), reached / costmap.width(), wx, wy);
    points.push_back({wx, wy});
  }
  if (points.size() == 1) points.push_back(points.front());
  result.waypoints = points;
  // One pose per cell along each straight segment (navfn's path has one per half cell), each
  // facing along its segment; the goal keeps its orientation.
  const double step = costmap.resolution();
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    const double dx = points[k + 1].x - points[k].x, dy = points[k + 1].y - points[k].y;
    const double length = std::hypot(dx, dy);
    result.length_m += length;
    const double yaw = length > 1e-9 ? std::atan2(dy, dx)
                                     : (result.poses.empty() ? goal.yaw : result.poses.back().yaw);
    // One pose per cell the segment crosses (its Chebyshev length in cells).
    const double cells = std::max(std::abs(dx), std::abs(dy)) / step;
    const int pieces = std::max(1, static_cast<int>(std::ceil(cells - 1e-6)));
    for (int s = 0; s < pieces; ++s) {
      const double t = double(s) / pieces;
      result.poses.push_back({points[k].x + t * dx, points[k].y + t * dy, yaw});
    }
  }
  result.poses.push_back({points.back().x, points.back().y, goal.yaw});
  return result;
}

}  // namespace shoring_nav
