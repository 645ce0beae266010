// The turbidity that drives attenuation (Γ, Eq. 17) for an estimate of either sky model.
//
// Γ is defined through Preetham's turbidity: β_M(T) (SPEC §1) was calibrated by the paper against
// Preetham's T. Hosek–Wilkie's T is a different quantity (on the measured morning of data/kider a
// Hosek–Wilkie fit gives T ≈ 5.4 where Preetham gives 2.2; Hosek–Wilkie skies of T = 2–8 look like
// Preetham skies of T ≈ 1.9–2.5). The conversion used here is the Preetham T whose sky best matches
// the Hosek–Wilkie sky: the estimator's own log-luminance fit (turbidity_fit.hpp, Preetham) of the
// noise-free Hosek–Wilkie luminance at the same sun and albedo, over a set of directions. For an
// estimate the directions are the ones it fitted: a misfit model's best T depends on which
// directions are fitted (by ±0.04 between an even spread and a camera's), so attenuation_turbidity
// is exactly what a Preetham estimate would say of the fitted Hosek–Wilkie sky seen the same way.
// Without directions (preetham_equivalent) an even spread is used: kEquivalenceDirections on a
// Fibonacci hemisphere, zenith < 85°, the circumsolar cap left out. The evidence
// (docs/sky_models.md, tests/capi/kider_golden_test.cpp): on the 15 measured captures the two
// models' attenuation turbidities agree within 0.15 on every capture.
#pragma once

#include <vector>

#include "core/common/direction.hpp"
#include "core/sky/sky_model.hpp"

namespace aerial {

constexpr int kEquivalenceDirections = 160;

struct AttenuationTurbidity {
  double turbidity = 0;
  double sigma = 0;  // σ of the model's T carried through the conversion's slope
  bool at_bound = false;  // the Preetham equivalent hit Preetham's domain bound
};

// Preetham T of the Hosek–Wilkie sky (T_hw, albedo, sun zenith). Checked (the Hosek–Wilkie domain).
AttenuationTurbidity preetham_equivalent(double hosek_turbidity, double ground_albedo,
                                         double sun_zenith_rad, double hosek_sigma = 0);

// attenuation_turbidity of an estimate: T itself for Preetham; for Hosek–Wilkie the Preetham fit
// of the Hosek–Wilkie sky over `views` (unit vectors above the horizon; the even spread when
// empty or fewer than 5), for the sun the estimate ended with.
AttenuationTurbidity attenuation_turbidity(SkyModel model, double turbidity, double sigma,
                                           double ground_albedo, const Direction& sun,
                                           const std::vector<glm::dvec3>& views = {});

}  // namespace aerial
