#include "core/estimate/attenuation_turbidity.hpp"

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/estimate/sky_shape.hpp"
#include "core/estimate/turbidity_estimator.hpp"
#include "core/estimate/turbidity_fit.hpp"
#include "core/sky/hosek_wilkie.hpp"
#include "core/sky/perez.hpp"

namespace aerial {
namespace {

constexpr double kCircumsolarRad = TurbidityEstimateOptions{}.circumsolar_rad;  // the estimator's
constexpr double kMaxViewZenithRad = 85.0 * M_PI / 180.0;
constexpr double kEquivalenceTurbidityMax = 12.0;

// Unit vectors of a Fibonacci spiral over the cap zenith < kMaxViewZenithRad (equal areas).
const std::vector<glm::dvec3>& equivalence_directions() {
  static const std::vector<glm::dvec3> dirs = [] {
    std::vector<glm::dvec3> v;
    const double z_min = std::cos(kMaxViewZenithRad);
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < kEquivalenceDirections; ++i) {
      const double z = 1.0 - (1.0 - z_min) * (i + 0.5) / kEquivalenceDirections;
      const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
      v.push_back({r * std::sin(golden * i), r * std::cos(golden * i), z});
    }
    return v;
  }();
  return dirs;
}

// The Preetham fit of the Hosek–Wilkie sky over the even spread, and the slope
// dT_P/dT_HW by the implicit-function theorem at the fit's minimum: with r_i = log F_P,i(T_P) + a −
// log F_HW,i(T_HW) and J = [∂log F_P,i/∂T_P, 1], the Gauss–Newton sensitivity of the solution is
// d(T_P, a)/dT_HW = (JᵀJ)⁻¹·Jᵀ·g, g_i = ∂log F_HW,i/∂T_HW (the tables' piecewise-constant slope,
// taken on the side towards the inside of the domain). One fit instead of two.
AttenuationTurbidity equivalent(double T_hw, double albedo, const Direction& sun, double sigma) {
  using Dual = ceres::Jet<double, 1>;
  const glm::dvec3 s = to_vector(sun);
  const double eta = M_PI / 2 - sun.zenith_rad;
  // Derivative on the side of T_HW that stays inside [1, 10]: at T = 10 the table below.
  const Dual T_dual(T_hw, 0);
  Dual p[kHosekParams + 1];
  hosek_channel_params(1, T_hw >= kHosekTurbidityMax ? T_dual - 1e-12 : T_dual, albedo, Dual(eta),
                       p);
  std::vector<glm::dvec3> views;
  std::vector<double> y, g;
  for (const glm::dvec3& v : equivalence_directions()) {
    const double cg = std::clamp(glm::dot(v, s), -1.0, 1.0);
    const double gamma = std::acos(cg);
    if (gamma < kCircumsolarRad) continue;
    const Dual F = hosek_F(p, Dual(std::max(v.z, 0.0)), Dual(gamma), Dual(cg));
    if (!(F.a > 0)) continue;
    views.push_back(v);
    y.push_back(F.a);
    g.push_back(F.v[0] / F.a);
  }
  // Preetham over [1.7, kEquivalenceTurbidityMax] with a 16-point scan: the whole Hosek–Wilkie
  // domain maps into [1.7, 6.5], and the far basin of these fits (T ≈ 19 for a Hosek–Wilkie T = 2
  // sky) stays out of reach.
  TurbidityFitOptions o;
  o.turbidity_max = kEquivalenceTurbidityMax;
  o.scan_points = 16;
  const LuminanceSamples samples = make_luminance_samples(views, y);
  const TurbidityFit fit = fit_turbidity(samples, {}, sun, o);
  AttenuationTurbidity out;
  out.turbidity = fit.turbidity;
  out.at_bound = fit.at_bound;
  if (fit.at_bound || !(sigma > 0)) return out;
  const SkyShape shape(SkyModel::Preetham, 0.0, sun.zenith_rad);
  double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const double cg = std::clamp(glm::dot(views[i], s), -1.0, 1.0);
    const double jt =
        shape.log_F(Dual(fit.turbidity, 0), shape.view_cos(views[i].z), std::acos(cg), cg).v[0];
    a11 += jt * jt, a12 += jt, a22 += 1.0, b1 += jt * g[i], b2 += g[i];
  }
  const double det = a11 * a22 - a12 * a12;
  const double slope = det > 0 ? (a22 * b1 - a12 * b2) / det : 0.0;
  out.sigma = std::fabs(slope) * sigma;
  return out;
}

}  // namespace

AttenuationTurbidity preetham_equivalent(double T_hw, double albedo, double sun_zenith_rad,
                                         double hosek_sigma) {
  check_hosek_domain(T_hw, albedo, M_PI / 2 - sun_zenith_rad);
  // The even spread is symmetric enough that the sun's azimuth does not matter; fix it at 0.
  return equivalent(T_hw, albedo, Direction{sun_zenith_rad, 0.0}, hosek_sigma);
}

AttenuationTurbidity attenuation_turbidity(SkyModel model, double turbidity, double sigma,
                                           double albedo, const Direction& sun) {
  if (model == SkyModel::Preetham) {
    AttenuationTurbidity out;
    out.turbidity = turbidity;
    out.sigma = sigma;
    return out;
  }
  return preetham_equivalent(turbidity, albedo, sun.zenith_rad, sigma);
}

}  // namespace aerial
