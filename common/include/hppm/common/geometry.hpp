#pragma once
/// @file geometry.hpp
/// Plain geometric value types shared by every component. Units are the map's units
/// (metres for robot maps, normalised units for the paper's maps). No Eigen here: public
/// structs stay plain so clients need no numeric library.

#include <cmath>
#include <vector>

namespace hppm::common {

/// A point or vector in the map frame.
struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  friend Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
  friend bool operator==(Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }
};

inline double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
inline double cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}
inline double norm(Vec2 a) {
  return std::hypot(a.x, a.y);
}
inline double distance(Vec2 a, Vec2 b) {
  return norm(a - b);
}

/// A circular prohibited area (paper eq. 9): centre (x, y), radius r > 0.
struct Circle {
  double x = 0.0;
  double y = 0.0;
  double r = 0.0;
};

/// Closed axis-aligned rectangle [min.x, max.x] x [min.y, max.y].
struct Bounds {
  Vec2 min;
  Vec2 max;

  double width() const { return max.x - min.x; }
  double height() const { return max.y - min.y; }
  bool contains(Vec2 p) const {
    return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y;
  }
};

/// A polyline; consecutive vertices are joined by straight segments.
using Polyline = std::vector<Vec2>;

/// Euclidean length of a polyline (0 for fewer than two vertices).
double polylineLength(const Polyline& path);

}  // namespace hppm::common
