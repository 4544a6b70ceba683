// Small 2D types shared by the costmap, the planners, the filter and the simulator.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace shoring_nav {

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

struct Pose2D {
  double x = 0.0;    // m
  double y = 0.0;    // m
  double yaw = 0.0;  // rad
};

struct Twist2D {
  double v = 0.0;  // forward speed, m/s
  double w = 0.0;  // yaw rate, rad/s
};

using Polygon = std::vector<Point2>;

inline double normalizeAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// a then b: the pose b, given in the frame whose pose is a, expressed in a's parent frame.
inline Pose2D compose(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, normalizeAngle(a.yaw + b.yaw)};
}

inline double distance(const Pose2D& a, const Pose2D& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

// Footprint as costmap_2d writes it: "[[x1, y1], [x2, y2], ...]" (m, robot frame), at least 3
// points. Throws std::invalid_argument naming the problem.
Polygon parseFootprint(const std::string& text);
// A regular polygon approximating a circle of the given radius (costmap_2d's robot_radius).
Polygon circleFootprint(double radius_m, int sides = 16);
// Distance from the origin to the nearest edge / farthest vertex (costmap_2d's definitions).
double inscribedRadius(const Polygon& footprint);
double circumscribedRadius(const Polygon& footprint);
Polygon transformFootprint(const Polygon& footprint, const Pose2D& pose);
bool pointInPolygon(const Polygon& polygon, const Point2& p);

}  // namespace shoring_nav
