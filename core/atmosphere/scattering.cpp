#include "core/atmosphere/scattering.hpp"

#include <cmath>
#include <vector>

#include "core/spectral/embedded.hpp"
#include "core/spectral/grid.hpp"
#include "core/spectral/sensitivity.hpp"

namespace aerial {

// Rayleigh (Eq. 3): β_R(λ, h) = 8π³(n² − 1)² / (3Nλ⁴) · (6 + 3p_n)/(6 − 7p_n) · exp(−h/H_R).
// The paper's correction (Eq. 10–11) scales it by K_R so that β_R(550 nm, 0) = 0.0141 km⁻¹
// (McCartney's value) instead of 0.01356 km⁻¹. The baselines zhao/preetham1999 use Eq. 3 as is.
double beta_rayleigh_per_m(double wavelength_nm, double height_m, ScatteringModel model) {
  const double lambda_m = wavelength_nm * 1e-9;
  const double n2m1 = kAirRefractiveIndex * kAirRefractiveIndex - 1.0;
  const double king = (6.0 + 3.0 * kDepolarization) / (6.0 - 7.0 * kDepolarization);
  const double l2 = lambda_m * lambda_m;
  double beta = 8.0 * M_PI * M_PI * M_PI * n2m1 * n2m1 /
                (3.0 * kMolecularDensity_per_m3 * l2 * l2) * king *
                std::exp(-height_m / kRayleighScaleHeight_m);
  if (model == ScatteringModel::Morales2014) beta *= kRayleighCorrection;
  return beta;
}

// c(T) (docs/equations.md §1): Morales2014 (0.65T − 0.65)e-16, so β_M(T = 1) = 0 exactly (Eq. 5: T
// = 1 is a molecular atmosphere); Zhao (0.6544T − 0.6510)e-18; Preetham1999 as printed, (…)e-16 —
// 100× what his authors' code effectively uses (documented baseline, not a typo here).
double mie_concentration(double T, ScatteringModel model) {
  switch (model) {
    case ScatteringModel::Morales2014:
      return (0.65 * T - 0.65) * 1e-16;
    case ScatteringModel::Zhao:
      return (0.6544 * T - 0.6510) * 1e-18;
    case ScatteringModel::Preetham1999:
      return (0.6544 * T - 0.6510) * 1e-16;
  }
  return 0.0;
}

namespace {
struct KTable {
  std::vector<double> wavelength_nm, K;
};
const KTable& preetham_k() {
  static const KTable t = [] {
    auto cols = parse_numeric_csv(embedded::preetham_K_v4_300_800_1nm, "preetham_K_v4", 2);
    return KTable{cols[0], cols[1]};
  }();
  return t;
}
}  // namespace

double mie_fudge(double wavelength_nm, ScatteringModel model) {
  if (model == ScatteringModel::Morales2014) return kMieFudgeMorales;
  const KTable& t = preetham_k();
  // The table spans 300–800 nm; clamp to its ends beyond (flat there in the source data).
  const double w =
      std::fmin(std::fmax(wavelength_nm, t.wavelength_nm.front()), t.wavelength_nm.back());
  return interpolate_linear(t.wavelength_nm, t.K, w);
}

// Mie (Eq. 4, corrected in Eq. 12–14): β_M = 0.434·c(T)·π·(2π/λ)^(ν−2)·K·exp(−h/H_M).
double beta_mie_per_m(double wavelength_nm, double T, double height_m, ScatteringModel model) {
  const double lambda_m = wavelength_nm * 1e-9;
  const double junge = std::pow(2.0 * M_PI / lambda_m, kJungeExponent - 2.0);
  return 0.434 * mie_concentration(T, model) * M_PI * junge * mie_fudge(wavelength_nm, model) *
         std::exp(-height_m / kMieScaleHeight_m);
}

double beta_mie_per_m_per_turbidity(double wavelength_nm, double height_m, ScatteringModel model) {
  // β_M is affine in T: the slope is β_M(T = 1) − β_M(T = 0) for every model.
  return beta_mie_per_m(wavelength_nm, 1.0, height_m, model) -
         beta_mie_per_m(wavelength_nm, 0.0, height_m, model);
}

}  // namespace aerial
