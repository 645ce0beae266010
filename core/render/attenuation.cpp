#include "core/render/attenuation.hpp"

#include <cmath>
#include <limits>

#include "core/atmosphere/optical_depth.hpp"
#include "core/atmosphere/scattering.hpp"
#include "core/common/error.hpp"
#include "core/common/validate.hpp"

namespace aerial {

AttenuationModel::AttenuationModel(const CameraResponse& response, const Atmosphere& atmosphere)
    : response_(response), atmosphere_(atmosphere) {
  check_atmosphere(atmosphere);
  const std::size_t n = response.wavelength_nm.size();
  beta_r_.resize(n);
  beta_m_.resize(n);
  // The paper evaluates β at the observer height h0 (horizontal path; docs/equations.md §1).
  for (std::size_t i = 0; i < n; ++i) {
    const double wl = response.wavelength_nm[i];
    beta_r_[i] = beta_rayleigh_per_m(wl, atmosphere.observer_height_m, atmosphere.model);
    beta_m_[i] =
        beta_mie_per_m(wl, atmosphere.turbidity, atmosphere.observer_height_m, atmosphere.model);
  }
}

// Eq. 17 as a weighted sum: Γ_c(s) = Σ_i w_c,i · exp(−(β_R,i·s_R + β_M,i·s_M)), with w_c the
// normalised trapezoid weights of q_c and s_R, s_M the effective path lengths (= s horizontally).
std::array<double, 3> AttenuationModel::gamma(double distance_m, double elevation_rad) const {
  // Exactly 1 at s = 0 (Eq. 17), not 1 − rounding of Σw: Eq. 16 then returns the object bit-exact.
  if (distance_m == 0.0) return {1.0, 1.0, 1.0};
  const double sin_a = std::sin(elevation_rad);
  const double s_r = effective_path_m(distance_m, sin_a, kRayleighScaleHeight_m);
  const double s_m = effective_path_m(distance_m, sin_a, kMieScaleHeight_m);
  std::array<double, 3> g{0, 0, 0};
  for (std::size_t i = 0; i < beta_r_.size(); ++i) {
    const double t = std::exp(-(beta_r_[i] * s_r + beta_m_[i] * s_m));
    for (int c = 0; c < 3; ++c) g[c] += response_.weight[c][i] * t;
  }
  for (double& v : g) v = std::fmin(std::fmax(v, 0.0), 1.0);  // rounding can leave 1 + 1e-16
  return g;
}

double AttenuationModel::distance_where_haze_reaches(double threshold, double elevation_rad) const {
  if (!(threshold > 0 && threshold < 1))
    fail(ErrorKind::InvalidArgument, "threshold = ", threshold, ": must be in (0, 1)");
  auto haze = [&](double s) {
    const auto g = gamma(s, elevation_rad);
    return 1.0 - std::fmin(g[0], std::fmin(g[1], g[2]));
  };
  double hi = 1.0;
  while (haze(hi) < threshold) {
    hi *= 2.0;
    if (hi > 1e9) return std::numeric_limits<double>::infinity();
  }
  double lo = 0.0;
  for (int it = 0; it < 60 && hi - lo > 1e-6 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (haze(mid) < threshold ? lo : hi) = mid;
  }
  return lo;  // haze(lo) < threshold: every pixel nearer than lo changes by less than threshold
}

const SpectralGrid& reference_grid() {
  static const SpectralGrid grid = make_grid(kReferenceStepNm);
  return grid;
}

std::array<double, 3> gamma_reference(const CameraSensitivity& camera, const Atmosphere& atmosphere,
                                      double distance_m, double elevation_rad) {
  return AttenuationModel(make_response(camera, reference_grid()), atmosphere)
      .gamma(distance_m, elevation_rad);
}

namespace {

// Slack on the elevation bounds ±π/2: a caller's π/2 computed in another way may differ from
// M_PI / 2 in the last bits.
constexpr double kElevationSlackRad = 1e-12;

void check_distances(double elevation_rad, const double* distance_m, std::int64_t count,
                     const double* gamma_rgb) {
  require_range(elevation_rad, -M_PI / 2 - kElevationSlackRad, M_PI / 2 + kElevationSlackRad,
                "elevation_rad");
  if (distance_m == nullptr) fail(ErrorKind::InvalidArgument, "distance_m is NULL");
  if (gamma_rgb == nullptr) fail(ErrorKind::InvalidArgument, "gamma_rgb is NULL");
  if (count < 0 || count > kMaxGammaDistances)
    fail(ErrorKind::InvalidArgument, "count = ", count, ": must be in [0, 2^28]");
  for (std::int64_t i = 0; i < count; ++i) {
    if (!std::isfinite(distance_m[i]) || distance_m[i] < 0)
      fail(ErrorKind::InvalidArgument, "distance_m[", i, "] = ", distance_m[i],
           ": distances must be finite and >= 0");
  }
}

}  // namespace

void gamma_at_distances(const CameraResponse& response, const Atmosphere& atmosphere,
                        double elevation_rad, const double* distance_m, std::int64_t count,
                        double* gamma_rgb) {
  check_distances(elevation_rad, distance_m, count, gamma_rgb);
  const AttenuationModel model(response, atmosphere);
  for (std::int64_t i = 0; i < count; ++i) {
    const auto g = model.gamma(distance_m[i], elevation_rad);
    for (int c = 0; c < 3; ++c) gamma_rgb[3 * i + c] = g[c];
  }
}

void gamma_reference_at_distances(const CameraSensitivity& camera, const Atmosphere& atmosphere,
                                  double elevation_rad, const double* distance_m,
                                  std::int64_t count, double* gamma_rgb) {
  check_distances(elevation_rad, distance_m, count, gamma_rgb);
  gamma_at_distances(make_response(camera, reference_grid()), atmosphere, elevation_rad, distance_m,
                     count, gamma_rgb);
}

}  // namespace aerial
