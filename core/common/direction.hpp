// Sky directions. World frame: x = east, y = north, z = up. Zenith θ from +z; azimuth φ clockwise
// from north (+y) towards east (+x), as in solar-position practice.
#pragma once

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace aerial {

struct Direction {
  double zenith_rad = 0;
  double azimuth_rad = 0;
};

inline glm::dvec3 to_vector(const Direction& d) {
  const double s = std::sin(d.zenith_rad);
  return {s * std::sin(d.azimuth_rad), s * std::cos(d.azimuth_rad), std::cos(d.zenith_rad)};
}

inline Direction to_direction(const glm::dvec3& v) {
  const glm::dvec3 u = glm::normalize(v);
  Direction d;
  d.zenith_rad = std::acos(std::fmax(-1.0, std::fmin(1.0, u.z)));
  double az = std::atan2(u.x, u.y);
  if (az < 0) az += 2 * M_PI;
  d.azimuth_rad = az;
  return d;
}

// Angle between two directions, robust near 0 and π (atan2 of |a×b| and a·b).
inline double angle_between(const Direction& a, const Direction& b) {
  const glm::dvec3 u = to_vector(a), v = to_vector(b);
  return std::atan2(glm::length(glm::cross(u, v)), glm::dot(u, v));
}

}  // namespace aerial
