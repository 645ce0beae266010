#include "core/sky/preetham.hpp"

#include <cmath>

#include "core/common/error.hpp"
#include "core/common/validate.hpp"
#include "core/sky/perez.hpp"

namespace aerial {

void check_sky_turbidity(double T, const char* what) {
  require_range(T, kSkyTurbidityMin, kSkyTurbidityMax, what);
}

void check_above_horizon(const Direction& d, const char* what) {
  require_finite(d.zenith_rad, what);
  require_finite(d.azimuth_rad, what);
  if (d.zenith_rad < 0 || d.zenith_rad >= M_PI / 2)
    fail(ErrorKind::OutOfDomain, what, ".zenith_rad = ", d.zenith_rad,
         ": the sky model needs a direction above the horizon, zenith in [0, pi/2)");
}

double zenith_luminance_cd_per_m2(double T, double theta_s) {
  // Preetham 1999 appendix: Y_z = (4.0453T − 4.9710)·tan χ − 0.2155T + 2.4192 (kcd/m²),
  // χ = (4/9 − T/120)(π − 2θ_s).
  const double chi = (4.0 / 9.0 - T / 120.0) * (M_PI - 2.0 * theta_s);
  const double Yz = (4.0453 * T - 4.9710) * std::tan(chi) - 0.2155 * T + 2.4192;
  if (!(Yz > 0))
    fail(ErrorKind::OutOfDomain, "turbidity = ", T, " with sun zenith ", theta_s,
         " rad: Preetham's zenith luminance fit is non-positive (", Yz, " kcd/m2) there");
  return 1000.0 * Yz;
}

std::array<double, 2> zenith_chromaticity(double T, double theta_s) {
  static constexpr double Mx[3][4] = {{0.00166, -0.00375, 0.00209, 0.0},
                                      {-0.02903, 0.06377, -0.03202, 0.00394},
                                      {0.11693, -0.21196, 0.06052, 0.25886}};
  static constexpr double My[3][4] = {{0.00275, -0.00610, 0.00317, 0.0},
                                      {-0.04214, 0.08970, -0.04153, 0.00516},
                                      {0.15346, -0.26756, 0.06670, 0.26688}};
  const double tv[3] = {T * T, T, 1.0};
  const double sv[4] = {theta_s * theta_s * theta_s, theta_s * theta_s, theta_s, 1.0};
  double x = 0, y = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) {
      x += tv[i] * Mx[i][j] * sv[j];
      y += tv[i] * My[i][j] * sv[j];
    }
  return {x, y};
}

double luminance_ratio_unchecked(double T, const Direction& sun, const Direction& view,
                                 const Direction& reference) {
  const PerezCoefficients k = perez_coefficients(PerezChannel::Y, T);
  const double f = perez_F(k, std::cos(view.zenith_rad), angle_between(view, sun));
  const double f_ref = perez_F(k, std::cos(reference.zenith_rad), angle_between(reference, sun));
  return f / f_ref;
}

double luminance_ratio(double T, const Direction& sun, const Direction& view,
                       const Direction& reference) {
  check_sky_turbidity(T);
  check_above_horizon(sun, "sun");
  check_above_horizon(view, "view");
  check_above_horizon(reference, "reference");
  return luminance_ratio_unchecked(T, sun, view, reference);
}

std::array<double, 3> zenith_xyY(double turbidity, double sun_zenith_rad) {
  check_sky_turbidity(turbidity);
  check_above_horizon(Direction{sun_zenith_rad, 0.0}, "sun");
  const auto xy = zenith_chromaticity(turbidity, sun_zenith_rad);
  return {xy[0], xy[1], zenith_luminance_cd_per_m2(turbidity, sun_zenith_rad)};
}

std::array<double, 3> sky_xyY(double T, const Direction& sun, const Direction& view) {
  check_sky_turbidity(T);
  check_above_horizon(sun, "sun");
  check_above_horizon(view, "view");
  const double cos_theta = std::cos(view.zenith_rad);
  const double gamma = angle_between(view, sun);
  const double theta_s = sun.zenith_rad;
  auto ratio = [&](PerezChannel c) {
    const PerezCoefficients k = perez_coefficients(c, T);
    return perez_F(k, cos_theta, gamma) / perez_F(k, 1.0, theta_s);
  };
  const auto xz = zenith_chromaticity(T, theta_s);
  const double Y = zenith_luminance_cd_per_m2(T, theta_s) * ratio(PerezChannel::Y);
  return {xz[0] * ratio(PerezChannel::x), xz[1] * ratio(PerezChannel::y), std::fmax(Y, 0.0)};
}

std::array<double, 3> xyY_to_XYZ(const std::array<double, 3>& c) {
  if (!(c[1] > 0)) return {0, 0, 0};
  return {c[0] / c[1] * c[2], c[2], (1.0 - c[0] - c[1]) / c[1] * c[2]};
}

}  // namespace aerial
