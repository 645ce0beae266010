#include "core/camera/projection.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"
#include "core/common/validate.hpp"

namespace aerial {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;
constexpr double kRotationTolerance = 1e-6;  // orthonormality of a caller rotation (double input)

// θ_d(θ) = θ(1 + k1θ² + k2θ⁴ + k3θ⁶ + k4θ⁸), the Kannala–Brandt / cv::fisheye distortion.
double kb_theta_d(const std::array<double, 4>& k, double theta) {
  const double t2 = theta * theta;
  return theta * (1 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
}
double kb_theta_d_derivative(const std::array<double, 4>& k, double theta) {
  const double t2 = theta * theta;
  return 1 + t2 * (3 * k[0] + t2 * (5 * k[1] + t2 * (7 * k[2] + t2 * 9 * k[3])));
}

// P(θ) = c1θ + … + c6θ⁶ and its derivative (fisheye polynomial).
double poly_r(const std::array<double, kRadialPolynomialTerms>& c, double t) {
  double r = 0;
  for (int k = kRadialPolynomialTerms - 1; k >= 0; --k) r = (r + c[k]) * t;
  return r;
}
double poly_r_derivative(const std::array<double, kRadialPolynomialTerms>& c, double t) {
  double d = 0;
  for (int k = kRadialPolynomialTerms - 1; k >= 0; --k) d = d * t + (k + 1) * c[k];
  return d;
}

// OpenCV's pinhole distortion of normalised coordinates (k1, k2 radial; p1, p2 tangential).
void pinhole_distort(const std::array<double, 4>& d, double x, double y, double* xd, double* yd) {
  const double r2 = x * x + y * y, radial = 1 + r2 * (d[0] + r2 * d[1]);
  *xd = x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
  *yd = y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
}

// Its inverse by fixed-point iteration (as cv::undistortPoints); false when it does not settle.
bool pinhole_undistort(const std::array<double, 4>& d, double xd, double yd, double* x, double* y) {
  double u = xd, v = yd;
  for (int it = 0; it < 50; ++it) {
    const double r2 = u * u + v * v, radial = 1 + r2 * (d[0] + r2 * d[1]);
    if (!(radial > 0)) return false;
    const double dx = 2 * d[2] * u * v + d[3] * (r2 + 2 * u * u);
    const double dy = d[2] * (r2 + 2 * v * v) + 2 * d[3] * u * v;
    u = (xd - dx) / radial;
    v = (yd - dy) / radial;
  }
  double cx, cy;
  pinhole_distort(d, u, v, &cx, &cy);
  if (!(std::hypot(cx - xd, cy - yd) <= 1e-9 * (1 + std::hypot(xd, yd)))) return false;
  *x = u;
  *y = v;
  return true;
}

bool is_fisheye(ProjectionKind k) {
  return k == ProjectionKind::FisheyeEquidistant || k == ProjectionKind::FisheyeEquisolid ||
         k == ProjectionKind::FisheyePolynomial;
}

}  // namespace

void validate_projection(const Projection& p) {
  if (p.width <= 0 || p.height <= 0 || p.width > (1 << 16) || p.height > (1 << 16))
    fail(ErrorKind::InvalidArgument, "projection size = ", p.width, "x", p.height,
         ": width and height must be in [1, 65536]");
  switch (p.kind) {
    case ProjectionKind::FisheyeEquidistant:
    case ProjectionKind::FisheyeEquisolid:
    case ProjectionKind::Equirectangular:
    case ProjectionKind::KannalaBrandt:
    case ProjectionKind::FisheyePolynomial:
    case ProjectionKind::Pinhole:
      break;
    default:
      fail(ErrorKind::InvalidArgument, "projection.kind = ", static_cast<int>(p.kind),
           ": expected 0..5");
  }
  require_finite(p.center_offset_px[0], "projection.center_offset_px[0]");
  require_finite(p.center_offset_px[1], "projection.center_offset_px[1]");
  require_finite(p.radius_px, "projection.radius_px");
  if (p.radius_px < 0)
    fail(ErrorKind::InvalidArgument, "projection.radius_px = ", p.radius_px,
         ": must be >= 0 (0: half the smaller image side)");
  if (p.kind == ProjectionKind::FisheyePolynomial) {
    for (int i = 0; i < kRadialPolynomialTerms; ++i)
      require_finite(p.radial_polynomial[i], "projection.radial_polynomial");
    if (!(p.radial_polynomial[0] > 0))
      fail(ErrorKind::InvalidArgument, "projection.radial_polynomial[0] = ", p.radial_polynomial[0],
           ": c1 must be > 0 (r must grow with the zenith angle)");
  }
  require_finite(p.north_rad, "projection.north_rad");
  require_finite(p.fov_rad, "projection.fov_rad");
  if (p.kind == ProjectionKind::FisheyeEquidistant || p.kind == ProjectionKind::FisheyeEquisolid) {
    if (!(p.fov_rad > 0 && p.fov_rad <= kTwoPi))
      fail(ErrorKind::InvalidArgument, "projection.fov_rad = ", p.fov_rad,
           ": fisheye field of view must be in (0, 2*pi]");
  }
  if (p.kind == ProjectionKind::KannalaBrandt || p.kind == ProjectionKind::Pinhole) {
    for (int i = 0; i < 9; ++i) require_finite(p.camera_matrix[i], "projection.camera_matrix");
    for (int i = 0; i < 4; ++i) require_finite(p.distortion[i], "projection.distortion");
    if (!(p.camera_matrix[0] > 0) || !(p.camera_matrix[4] > 0))
      fail(ErrorKind::InvalidArgument, "projection.camera_matrix: fx = ", p.camera_matrix[0],
           ", fy = ", p.camera_matrix[4], ": focal lengths must be > 0");
  }
  const auto& R = p.rotation;
  for (int i = 0; i < 9; ++i) require_finite(R[i], "projection.rotation");
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double dot = 0;
      for (int k = 0; k < 3; ++k) dot += R[3 * k + i] * R[3 * k + j];
      if (std::fabs(dot - (i == j ? 1.0 : 0.0)) > kRotationTolerance)
        fail(ErrorKind::InvalidArgument, "projection.rotation: column ", i, " · column ", j, " = ",
             dot, ": expected an orthonormal matrix");
    }
  const double det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
                     R[2] * (R[3] * R[7] - R[4] * R[6]);
  if (det < 0)
    fail(ErrorKind::InvalidArgument, "projection.rotation: determinant = ", det,
         ": expected a rotation (+1), not a reflection");
}

Projector::Projector(const Projection& p) : p_(p) {
  validate_projection(p);
  cx_ = 0.5 * p.width;
  cy_ = 0.5 * p.height;
  radius_ = 0.5 * std::min(p.width, p.height);
  if (is_fisheye(p.kind)) {
    cx_ += p.center_offset_px[0];
    cy_ += p.center_offset_px[1];
    if (p.radius_px > 0) radius_ = p.radius_px;
  }
  if (p.kind == ProjectionKind::FisheyePolynomial) {
    // Invertible while r grows: stop at the first turning point (or at π).
    poly_theta_max_ = M_PI;
    for (double t = 0; t <= M_PI; t += 1e-3)
      if (poly_r_derivative(p.radial_polynomial, t) <= 0) {
        poly_theta_max_ = t;
        break;
      }
  }
  const double half_fov = 0.5 * p.fov_rad;
  if (p.kind == ProjectionKind::FisheyeEquidistant) focal_ = radius_ / half_fov;
  if (p.kind == ProjectionKind::FisheyeEquisolid)
    focal_ = radius_ / (2.0 * std::sin(0.5 * half_fov));
  if (p.kind == ProjectionKind::KannalaBrandt) {
    // The inverse θ_d → θ is unique only while θ_d grows; stop at the first turning point.
    kb_theta_max_ = M_PI;
    for (double t = 0; t <= M_PI; t += 1e-3)
      if (kb_theta_d_derivative(p.distortion, t) <= 0) {
        kb_theta_max_ = t;
        break;
      }
  }
  cos_north_ = std::cos(p.north_rad);
  sin_north_ = std::sin(p.north_rad);
  static const std::array<double, 9> kIdentity{1, 0, 0, 0, 1, 0, 0, 0, 1};
  identity_rotation_ = p.rotation == kIdentity;
}

bool Projector::pixel_to_vector(double x, double y, glm::dvec3* out) const {
  if (!std::isfinite(x) || !std::isfinite(y)) return false;
  double e = 0, n = 0, u = 0;  // upward-camera local frame before the north offset
  switch (p_.kind) {
    case ProjectionKind::FisheyeEquidistant:
    case ProjectionKind::FisheyeEquisolid: {
      const double dx = x - cx_, dy = y - cy_;
      const double r = std::hypot(dx, dy);
      if (r > radius_) return false;
      const double theta = p_.kind == ProjectionKind::FisheyeEquidistant
                               ? r / focal_
                               : 2.0 * std::asin(std::min(1.0, r / (2.0 * focal_)));
      const double s = std::sin(theta);
      // Top of the image (dy < 0) is north, left (dx < 0) is east.
      e = r > 0 ? -dx / r * s : 0;
      n = r > 0 ? -dy / r * s : 0;
      u = std::cos(theta);
      break;
    }
    case ProjectionKind::Equirectangular: {
      if (x < 0 || y < 0 || x > p_.width || y > p_.height) return false;
      const double theta = M_PI * y / p_.height;
      const double phi = kTwoPi * x / p_.width;
      e = std::sin(theta) * std::sin(phi);
      n = std::sin(theta) * std::cos(phi);
      u = std::cos(theta);
      break;
    }
    case ProjectionKind::KannalaBrandt: {
      if (x < 0 || y < 0 || x > p_.width || y > p_.height) return false;
      const auto& K = p_.camera_matrix;
      const double b = (y - 0.5 - K[5]) / K[4];
      const double a = (x - 0.5 - K[2] - K[1] * b) / K[0];
      const double theta_d = std::hypot(a, b);
      if (theta_d > kb_theta_d(p_.distortion, kb_theta_max_)) return false;
      // Newton on θ_d(θ) = θ_d, monotonic on [0, θ_max]; start at θ = θ_d.
      double theta = std::min(theta_d, kb_theta_max_);
      for (int it = 0; it < 30; ++it) {
        const double f = kb_theta_d(p_.distortion, theta) - theta_d;
        const double df = kb_theta_d_derivative(p_.distortion, theta);
        if (!(df > 0)) break;
        const double step = f / df;
        theta = std::clamp(theta - step, 0.0, kb_theta_max_);
        if (std::fabs(step) < 1e-14) break;
      }
      if (std::fabs(kb_theta_d(p_.distortion, theta) - theta_d) > 1e-9) return false;
      const double s = std::sin(theta);
      const double X = theta_d > 0 ? s * a / theta_d : 0;
      const double Y = theta_d > 0 ? s * b / theta_d : 0;
      e = -X;  // OpenCV X (right) is west for the upward camera
      n = -Y;  // OpenCV Y (down) is south
      u = std::cos(theta);
      break;
    }
    case ProjectionKind::FisheyePolynomial: {
      const double dx = x - cx_, dy = y - cy_;
      const double rho = std::hypot(dx, dy) / radius_;  // = P(θ)
      if (rho > poly_r(p_.radial_polynomial, poly_theta_max_)) return false;
      // Newton on P(θ) = ρ, monotonic on [0, θ_max]; start from the linear term.
      double theta = std::min(rho / p_.radial_polynomial[0], poly_theta_max_);
      for (int it = 0; it < 30; ++it) {
        const double f = poly_r(p_.radial_polynomial, theta) - rho;
        const double df = poly_r_derivative(p_.radial_polynomial, theta);
        if (!(df > 0)) break;
        const double step = f / df;
        theta = std::clamp(theta - step, 0.0, poly_theta_max_);
        if (std::fabs(step) < 1e-14) break;
      }
      if (std::fabs(poly_r(p_.radial_polynomial, theta) - rho) > 1e-9) return false;
      const double r = rho * radius_, s = std::sin(theta);
      e = r > 0 ? -dx / r * s : 0;
      n = r > 0 ? -dy / r * s : 0;
      u = std::cos(theta);
      break;
    }
    case ProjectionKind::Pinhole: {
      if (x < 0 || y < 0 || x > p_.width || y > p_.height) return false;
      const auto& K = p_.camera_matrix;
      const double yd = (y - 0.5 - K[5]) / K[4];
      const double xd = (x - 0.5 - K[2] - K[1] * yd) / K[0];
      double xn, yn;
      if (!pinhole_undistort(p_.distortion, xd, yd, &xn, &yn)) return false;
      const double len = std::sqrt(xn * xn + yn * yn + 1);
      e = -xn / len;  // camera axes as Kannala–Brandt's: X west, Y south, Z up
      n = -yn / len;
      u = 1 / len;
      break;
    }
  }
  if (p_.mirrored) e = -e;
  {
    // Azimuth offset: φ = north_rad + φ_local (clockwise from north).
    const double cn = cos_north_, sn = sin_north_;
    const double e2 = e * cn + n * sn, n2 = n * cn - e * sn;
    e = e2;
    n = n2;
  }
  glm::dvec3 v(e, n, u);
  if (!identity_rotation_) {
    const auto& R = p_.rotation;
    v = glm::dvec3(R[0] * e + R[1] * n + R[2] * u, R[3] * e + R[4] * n + R[5] * u,
                   R[6] * e + R[7] * n + R[8] * u);
  }
  *out = v;
  return true;
}

bool Projector::pixel_to_direction(double x, double y, Direction* d) const {
  glm::dvec3 v;
  if (!pixel_to_vector(x, y, &v)) return false;
  *d = to_direction(v);
  return true;
}

bool Projector::direction_to_pixel(const Direction& d, double* x, double* y) const {
  if (!std::isfinite(d.zenith_rad) || !std::isfinite(d.azimuth_rad)) return false;
  return vector_to_pixel(to_vector(d), x, y);
}

bool Projector::vector_to_pixel(const glm::dvec3& v, double* x, double* y) const {
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) return false;
  glm::dvec3 w = v;
  if (!identity_rotation_) {
    const auto& R = p_.rotation;  // inverse of a rotation = its transpose
    w = glm::dvec3(R[0] * w.x + R[3] * w.y + R[6] * w.z, R[1] * w.x + R[4] * w.y + R[7] * w.z,
                   R[2] * w.x + R[5] * w.y + R[8] * w.z);
  }
  const double cn = cos_north_, sn = sin_north_;
  glm::dvec3 local(w.x * cn - w.y * sn, w.y * cn + w.x * sn, w.z);
  if (p_.mirrored) local.x = -local.x;
  return local_to_pixel(local, x, y);
}

bool Projector::local_to_pixel(const glm::dvec3& v, double* x, double* y) const {
  const double horiz = std::hypot(v.x, v.y);
  const double theta = std::atan2(horiz, v.z);
  double px = 0, py = 0;
  switch (p_.kind) {
    case ProjectionKind::FisheyeEquidistant:
    case ProjectionKind::FisheyeEquisolid: {
      if (theta > 0.5 * p_.fov_rad + 1e-12) return false;
      const double r = p_.kind == ProjectionKind::FisheyeEquidistant
                           ? focal_ * theta
                           : 2.0 * focal_ * std::sin(0.5 * theta);
      px = horiz > 0 ? cx_ - r * v.x / horiz : cx_;
      py = horiz > 0 ? cy_ - r * v.y / horiz : cy_;
      break;
    }
    case ProjectionKind::Equirectangular: {
      double phi = std::atan2(v.x, v.y);
      if (phi < 0) phi += kTwoPi;
      px = p_.width * phi / kTwoPi;
      py = p_.height * theta / M_PI;
      break;
    }
    case ProjectionKind::KannalaBrandt: {
      if (theta > kb_theta_max_) return false;
      const double X = -v.x, Y = -v.y;
      const double theta_d = kb_theta_d(p_.distortion, theta);
      const double a = horiz > 0 ? theta_d * X / horiz : 0;
      const double b = horiz > 0 ? theta_d * Y / horiz : 0;
      const auto& K = p_.camera_matrix;
      px = K[0] * a + K[1] * b + K[2] + 0.5;
      py = K[4] * b + K[5] + 0.5;
      break;
    }
    case ProjectionKind::FisheyePolynomial: {
      if (theta > poly_theta_max_) return false;
      const double r = radius_ * poly_r(p_.radial_polynomial, theta);
      px = horiz > 0 ? cx_ - r * v.x / horiz : cx_;
      py = horiz > 0 ? cy_ - r * v.y / horiz : cy_;
      break;
    }
    case ProjectionKind::Pinhole: {
      if (!(v.z > 0)) return false;
      double xd, yd;
      pinhole_distort(p_.distortion, -v.x / v.z, -v.y / v.z, &xd, &yd);
      const auto& K = p_.camera_matrix;
      px = K[0] * xd + K[1] * yd + K[2] + 0.5;
      py = K[4] * yd + K[5] + 0.5;
      break;
    }
  }
  if (!(px >= 0 && py >= 0 && px <= p_.width && py <= p_.height)) return false;
  *x = px;
  *y = py;
  return true;
}

}  // namespace aerial
