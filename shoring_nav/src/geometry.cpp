#include "shoring_nav/geometry.h"

#include <algorithm>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace shoring_nav {

Polygon parseFootprint(const std::string& text) {
  // Reads numbers between the brackets; the nesting must be [[x, y], ...].
  Polygon polygon;
  std::size_t i = 0;
  auto skip = [&]() {
    while (i < text.size() && (std::isspace(static_cast<unsigned char>(text[i])) || text[i] == ','))
      ++i;
  };
  auto expect = [&](char c) {
    skip();
    if (i >= text.size() || text[i] != c) {
      throw std::invalid_argument("footprint '" + text + "': expected '" + std::string(1, c) +
                                  "' at character " + std::to_string(i));
    }
    ++i;
  };
  auto number = [&]() {
    skip();
    const char* begin = text.c_str() + i;
    char* end = nullptr;
    const double value = std::strtod(begin, &end);
    if (end == begin) {
      throw std::invalid_argument("footprint '" + text + "': expected a number at character " +
                                  std::to_string(i));
    }
    i += static_cast<std::size_t>(end - begin);
    return value;
  };
  expect('[');
  skip();
  while (i < text.size() && text[i] == '[') {
    ++i;
    Point2 p;
    p.x = number();
    p.y = number();
    expect(']');
    polygon.push_back(p);
    skip();
  }
  expect(']');
  skip();
  if (i != text.size()) {
    throw std::invalid_argument("footprint '" + text + "': trailing characters");
  }
  if (polygon.size() < 3) {
    throw std::invalid_argument("footprint '" + text + "': needs at least 3 points, has " +
                                std::to_string(polygon.size()));
  }
  return polygon;
}

Polygon circleFootprint(double radius_m, int sides) {
  Polygon polygon;
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * M_PI * k / sides;
    polygon.push_back({radius_m * std::cos(a), radius_m * std::sin(a)});
  }
  return polygon;
}

namespace {
double pointSegmentDistance(const Point2& p, const Point2& a, const Point2& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0.0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}
}  // namespace

double inscribedRadius(const Polygon& footprint) {
  double radius = std::numeric_limits<double>::max();
  for (std::size_t k = 0; k < footprint.size(); ++k) {
    const Point2& a = footprint[k];
    const Point2& b = footprint[(k + 1) % footprint.size()];
    radius = std::min(radius, pointSegmentDistance({0.0, 0.0}, a, b));
  }
  return radius;
}

double circumscribedRadius(const Polygon& footprint) {
  double radius = 0.0;
  for (const Point2& p : footprint) radius = std::max(radius, std::hypot(p.x, p.y));
  return radius;
}

Polygon transformFootprint(const Polygon& footprint, const Pose2D& pose) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  Polygon out;
  out.reserve(footprint.size());
  for (const Point2& p : footprint)
    out.push_back({pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y});
  return out;
}

bool pointInPolygon(const Polygon& polygon, const Point2& p) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Point2& a = polygon[i];
    const Point2& b = polygon[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) {
      inside = !inside;
    }
  }
  return inside;
}

}  // namespace shoring_nav
