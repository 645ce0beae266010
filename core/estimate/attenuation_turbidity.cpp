#include "core/estimate/attenuation_turbidity.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/estimate/turbidity_fit.hpp"
#include "core/sky/hosek_wilkie.hpp"
#include "core/sky/perez.hpp"

namespace aerial {
namespace {

constexpr double kCircumsolarRad = 10.0 * M_PI / 180.0;  // as the estimator's default
constexpr double kMaxViewZenithRad = 85.0 * M_PI / 180.0;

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

double equivalent_T(double T_hw, double albedo, const Direction& sun) {
  const glm::dvec3 s = to_vector(sun);
  const double eta = M_PI / 2 - sun.zenith_rad;
  double p[kHosekParams + 1];
  hosek_channel_params(1, T_hw, albedo, eta, p);
  std::vector<glm::dvec3> views;
  std::vector<double> y;
  for (const glm::dvec3& v : equivalence_directions()) {
    const double cg = std::clamp(glm::dot(v, s), -1.0, 1.0);
    if (std::acos(cg) < kCircumsolarRad) continue;
    views.push_back(v);
    y.push_back(hosek_F(p, v.z, std::acos(cg), cg) * p[kHosekParams]);
  }
  TurbidityFitOptions o;  // Preetham over its whole domain
  const LuminanceSamples samples = make_luminance_samples(views, y);
  const TurbidityFit fit = fit_turbidity(samples, {}, sun, o);
  return fit.turbidity;
}

}  // namespace

AttenuationTurbidity preetham_equivalent(double T_hw, double albedo, double sun_zenith_rad,
                                         double hosek_sigma) {
  check_hosek_domain(T_hw, albedo, M_PI / 2 - sun_zenith_rad);
  const Direction sun{sun_zenith_rad, 0.0};  // the sky is symmetric about the sun's azimuth
  AttenuationTurbidity out;
  out.turbidity = equivalent_T(T_hw, albedo, sun);
  out.at_bound = out.turbidity <= kSkyTurbidityMin + 1e-9 || out.turbidity >= kSkyTurbidityMax - 1e-9;
  if (hosek_sigma > 0 || !std::isfinite(hosek_sigma)) {
    // Slope dT_P/dT_HW by a central difference of ±0.25 (a quarter of the tables' spacing: the
    // Hosek–Wilkie parameters are piecewise linear in T, so a smaller step would see one piece).
    const double h = 0.25;
    const double lo = std::max(kHosekTurbidityMin, T_hw - h), hi = std::min(kHosekTurbidityMax, T_hw + h);
    const double slope = (equivalent_T(hi, albedo, sun) - equivalent_T(lo, albedo, sun)) / (hi - lo);
    out.sigma = std::fabs(slope) * hosek_sigma;
  }
  return out;
}

AttenuationTurbidity attenuation_turbidity(SkyModel model, double turbidity, double sigma,
                                           double albedo, double sun_zenith_rad) {
  if (model == SkyModel::Preetham) {
    AttenuationTurbidity out;
    out.turbidity = turbidity;
    out.sigma = sigma;
    return out;
  }
  return preetham_equivalent(turbidity, albedo, sun_zenith_rad, sigma);
}

}  // namespace aerial
