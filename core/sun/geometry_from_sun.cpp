#include "core/sun/geometry_from_sun.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/error.hpp"
#include "core/common/validate.hpp"
#include "core/sun/solar_position.hpp"

namespace aerial {
namespace {

constexpr int kMinFixes = 4;
constexpr int kIterations = 100;
constexpr double kSecondsPerHour = 3600.0;

struct SunAt {
  double theta, phi;  // apparent zenith, azimuth (rad)
};

// One handedness and clock offset: Gauss–Newton (Levenberg–Marquardt damped) over
// p = (cx, cy, k, north) for px = cx − k·θ·s·sin(φ − north), py = cy − k·θ·cos(φ − north), s = −1
// for a mirrored image (the projection's convention, core/camera/projection.hpp).
double fit_one(const std::vector<SunFix>& fixes, const std::vector<SunAt>& sun, double s, int width,
               int height, Eigen::Vector4d* best) {
  const int n = static_cast<int>(fixes.size());
  Eigen::Vector4d p(0.5 * width, 0.5 * height, 0, 0);
  {
    std::vector<double> k;
    double c = 0, si = 0;
    for (int i = 0; i < n; ++i) {
      const double dx = fixes[i].x - p[0], dy = fixes[i].y - p[1];
      if (sun[i].theta > 1e-3) k.push_back(std::hypot(dx, dy) / sun[i].theta);
      const double psi = std::atan2(-s * dx, -dy);
      c += std::cos(sun[i].phi - psi), si += std::sin(sun[i].phi - psi);
    }
    if (k.empty()) return std::numeric_limits<double>::infinity();
    std::nth_element(k.begin(), k.begin() + k.size() / 2, k.end());
    p[2] = k[k.size() / 2];
    p[3] = std::atan2(si, c);
  }
  auto residuals = [&](const Eigen::Vector4d& q, Eigen::VectorXd* r, Eigen::MatrixXd* J) {
    r->resize(2 * n);
    if (J) J->setZero(2 * n, 4);
    for (int i = 0; i < n; ++i) {
      const double psi = sun[i].phi - q[3], t = sun[i].theta;
      const double sp = std::sin(psi), cp = std::cos(psi);
      (*r)[2 * i] = q[0] - q[2] * t * s * sp - fixes[i].x;
      (*r)[2 * i + 1] = q[1] - q[2] * t * cp - fixes[i].y;
      if (J) {
        (*J)(2 * i, 0) = 1, (*J)(2 * i, 2) = -t * s * sp, (*J)(2 * i, 3) = q[2] * t * s * cp;
        (*J)(2 * i + 1, 1) = 1, (*J)(2 * i + 1, 2) = -t * cp, (*J)(2 * i + 1, 3) = -q[2] * t * sp;
      }
    }
  };
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  residuals(p, &r, &J);
  double cost = r.squaredNorm(), lambda = 1e-3;
  for (int it = 0; it < kIterations; ++it) {
    const Eigen::Matrix4d A = J.transpose() * J;
    const Eigen::Vector4d g = J.transpose() * r;
    Eigen::Matrix4d D = A;
    D.diagonal() *= 1 + lambda;
    const Eigen::Vector4d step = D.ldlt().solve(-g);
    if (!step.allFinite()) break;
    const Eigen::Vector4d q = p + step;
    Eigen::VectorXd rq;
    residuals(q, &rq, nullptr);
    const double cq = rq.squaredNorm();
    if (cq < cost) {
      p = q, cost = cq, lambda = std::max(lambda / 10, 1e-12);
      residuals(p, &r, &J);
      if (step.norm() < 1e-12 * (1 + p.norm())) break;
    } else {
      lambda *= 10;
      if (lambda > 1e12) break;
    }
  }
  *best = p;
  return std::sqrt(cost / n);
}

}  // namespace

GeometryFromSun fit_geometry_from_sun(const std::vector<SunFix>& fixes,
                                      const GeometryFromSunOptions& o) {
  if (static_cast<int>(fixes.size()) < kMinFixes)
    fail(ErrorKind::InvalidArgument, "fixes: ", fixes.size(), " given; at least ", kMinFixes,
         " suns with their times are needed (4 unknowns, 2 coordinates each)");
  if (o.width <= 0 || o.height <= 0)
    fail(ErrorKind::InvalidArgument, "frame size ", o.width, "x", o.height, ": must be > 0");
  if (o.max_clock_offset_h < 0 || o.max_clock_offset_h > 24)
    fail(ErrorKind::InvalidArgument, "max_clock_offset_h = ", o.max_clock_offset_h,
         ": must be in [0, 24]");
  require_range(o.latitude_deg, -90, 90, "latitude_deg");
  require_range(o.longitude_deg, -180, 180, "longitude_deg");
  require_finite(o.elevation_m, "elevation_m");
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    require_finite(fixes[i].unix_time_s, "fixes[].unix_time_s");
    require_finite(fixes[i].x, "fixes[].x");
    require_finite(fixes[i].y, "fixes[].y");
  }
  GeometryFromSun out;
  out.fixes = static_cast<int>(fixes.size());
  double best_rms = std::numeric_limits<double>::infinity();
  Eigen::Vector4d best_p;
  double best_s = 1;
  std::vector<SunAt> sun(fixes.size());
  for (int h = -o.max_clock_offset_h; h <= o.max_clock_offset_h; ++h) {
    bool above = true;
    for (std::size_t i = 0; i < fixes.size() && above; ++i) {
      SolarQuery q;
      q.unix_time_s = fixes[i].unix_time_s + h * kSecondsPerHour;
      q.latitude_deg = o.latitude_deg;
      q.longitude_deg = o.longitude_deg;
      q.elevation_m = o.elevation_m;
      const SolarPosition sp = solar_position(q);
      sun[i] = {sp.apparent_zenith_rad, sp.azimuth_rad};
      above = sp.apparent_zenith_rad < M_PI / 2;
    }
    if (!above) continue;
    for (double s : {1.0, -1.0}) {
      Eigen::Vector4d p;
      const double rms = fit_one(fixes, sun, s, o.width, o.height, &p);
      if (rms < best_rms && p[2] > 0) {
        best_rms = rms, best_p = p, best_s = s;
        out.clock_offset_h = h;
      }
    }
  }
  if (!std::isfinite(best_rms))
    fail(ErrorKind::NoData, "fixes: no clock offset within ±", o.max_clock_offset_h,
         " h puts the sun above the horizon at every fix");
  Projection& pr = out.projection;
  pr.kind = ProjectionKind::FisheyeEquidistant;
  pr.width = o.width;
  pr.height = o.height;
  pr.center_offset_px = {best_p[0] - 0.5 * o.width, best_p[1] - 0.5 * o.height};
  pr.radius_px = 0.5 * std::min(o.width, o.height);
  pr.fov_rad = std::min(2 * M_PI, 2 * pr.radius_px / best_p[2]);  // equidistant: focal = k
  double north = std::fmod(best_p[3], 2 * M_PI);
  if (north < 0) north += 2 * M_PI;
  pr.north_rad = north;
  pr.mirrored = best_s < 0;
  out.pixels_per_rad = best_p[2];
  out.rms_px = best_rms;
  out.rms_rad = best_rms / best_p[2];
  return out;
}

}  // namespace aerial
