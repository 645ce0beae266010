// Sky-frame projections: pixel ↔ sky direction (docs/conventions.md "Sky projections").
//
// Pixel coordinates are continuous: pixel (i, j) covers [i, i+1) × [j, j+1), so its centre is at
// (i + 0.5, j + 0.5). The world frame is direction.hpp's (x = east, y = north, z = up).
//
// Conventions for a camera looking straight up (rotation = identity):
//  - fisheye (equidistant r = f·θ, equisolid r = 2f·sin(θ/2)): the image centre is the zenith; the
//    circle of radius min(W, H)/2 spans fov_rad; the image top has azimuth north_rad and east
//    (north
//    + 90°) lies at the LEFT, as the sky is seen from below.
//  - equirectangular: row y spans zenith θ = π·y/H (top = zenith, bottom = nadir); column x has
//    azimuth north_rad + 2π·x/W (azimuth increases to the right).
//  - Kannala–Brandt (OpenCV cv::fisheye): a ray at angle θ from the optical axis lands at
//    θ_d = θ(1 + k1θ² + k2θ⁴ + k3θ⁶ + k4θ⁸), u = fx·θ_d·X/r + cx, v = fy·θ_d·Y/r + cy (OpenCV pixel
//    coordinates, centre of the first pixel at 0, so u = x − 0.5). OpenCV's camera axes (X right,
//    Y down, Z forward) map to the upward camera as X = west, Y = south, Z = up, which gives the
//    same "north at top, east at left" picture as the fisheye kinds; north_rad rotates as for them.
//  - fisheye polynomial (real fisheye lenses, e.g. the Sigma 8 mm of the Kider rig): a ray at θ
//    lands at radius r = R·(c1θ + c2θ² + … + c6θ⁶) from the optical centre, R = radius_px;
//    oriented like the other fisheye kinds.
//  - pinhole (an ordinary camera, OpenCV's model with K and D = k1, k2, p1, p2): a ray with camera
//    coordinates (X, Y, Z), Z > 0, lands at x' = X/Z, y' = Y/Z distorted radially and
//    tangentially, u = fx·x'' + s·y'' + cx, v = fy·y'' + cy (OpenCV pixel coordinates as for
//    Kannala–Brandt, same camera axes). Only the half-space in front of the camera is in view.
//  - center_offset_px moves the optical centre of the fisheye kinds (equidistant, equisolid,
//    polynomial) from the image centre: real lenses sit a few pixels off it.
//  - mirrored: the image is a map of the sky (east right of north) rather than the sky seen from
//    below (east left of north, the default): the east–west axis is flipped before north_rad.
//  - rotation (camera → world, row-major) is applied last, for tilted rigs: the direction computed
//    as for an upward camera is rotated by it.
#pragma once

#include <array>

#include "core/common/direction.hpp"

namespace aerial {

enum class ProjectionKind {
  FisheyeEquidistant = 0,
  FisheyeEquisolid = 1,
  Equirectangular = 2,
  KannalaBrandt = 3,
  FisheyePolynomial = 4,
  Pinhole = 5
};

constexpr int kRadialPolynomialTerms = 6;

struct Projection {
  ProjectionKind kind = ProjectionKind::FisheyeEquidistant;
  int width = 0;
  int height = 0;
  double fov_rad = M_PI;
  double north_rad = 0;
  std::array<double, 9> camera_matrix{1, 0, 0, 0, 1, 0, 0, 0, 1};  // K, row-major
  std::array<double, 4> distortion{0, 0, 0, 0};  // Kannala–Brandt k1..k4; pinhole k1, k2, p1, p2
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};  // camera → world, row-major
  std::array<double, 2> center_offset_px{0, 0};  // fisheye optical centre − image centre (x, y)
  double radius_px = 0;  // fisheye image-circle radius; 0: min(width, height)/2
  std::array<double, kRadialPolynomialTerms> radial_polynomial{};  // c1..c6 (fisheye polynomial)
  bool mirrored = false;
};

// Throws InvalidArgument naming the field for sizes ≤ 0, non-finite values, fov outside (0, 2π],
// a K with fx, fy ≤ 0, a rotation that is not orthonormal with determinant +1 (tolerance 1e-6), a
// negative radius, or a radial polynomial that does not start increasing (c1 ≤ 0).
void validate_projection(const Projection& p);

// A projection prepared for fast per-pixel use (validated once, focal lengths precomputed).
class Projector {
 public:
  explicit Projector(const Projection& p);

  // Direction seen at pixel (x, y); false outside the image circle / the projection's domain.
  bool pixel_to_direction(double x, double y, Direction* d) const;
  // World unit vector version (no acos/atan2), false as above.
  bool pixel_to_vector(double x, double y, glm::dvec3* v) const;
  // Pixel where d lands; false when it lands outside the image or outside the field of view.
  bool direction_to_pixel(const Direction& d, double* x, double* y) const;
  // Same for a world unit vector.
  bool vector_to_pixel(const glm::dvec3& v, double* x, double* y) const;

  const Projection& projection() const { return p_; }

 private:
  bool local_to_pixel(const glm::dvec3& local, double* x, double* y) const;
  Projection p_;
  double cx_ = 0, cy_ = 0, radius_ = 0, focal_ = 0;
  double cos_north_ = 1, sin_north_ = 0;
  double kb_theta_max_ = M_PI;    // Kannala–Brandt: θ where θ_d(θ) stops increasing (or π)
  double poly_theta_max_ = M_PI;  // fisheye polynomial: θ where r(θ) stops increasing (or π)
  bool identity_rotation_ = true;
};

}  // namespace aerial
