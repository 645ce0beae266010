// The turbidity that drives attenuation (Γ, Eq. 17) for an estimate of either sky model.
//
// Γ is defined through Preetham's turbidity: β_M(T) (docs/equations.md §1) was calibrated by the
// paper against Preetham's T. Hosek–Wilkie's T is a different quantity (on the measured morning of
// data/kider a Hosek–Wilkie fit gives T ≈ 5.4 where Preetham gives 2.2; Hosek–Wilkie skies of T =
// 2–8 look like Preetham skies of T ≈ 1.8–2.5). The conversion used here is the Preetham T whose
// sky best matches the Hosek–Wilkie sky: the estimator's own log-luminance fit (turbidity_fit.hpp,
// Preetham) of the noise-free Hosek–Wilkie luminance at the same sun and albedo, over
// kEquivalenceDirections spread evenly over the sky (a Fibonacci hemisphere, zenith < 85°, the
// circumsolar cap left out as the estimator leaves it out). A fixed, even set, not the estimate's
// own samples: a misfit model's best T depends on which directions are fitted, so over a camera's
// ~100 random pixels it would move with every sample draw (most at high T), noise no filter should
// see. The evidence (docs/sky_models.md, tests/capi/kider_golden_test.cpp): on the 15 measured
// captures the two models' attenuation turbidities agree within 0.15 on every capture.
#pragma once

#include "core/common/direction.hpp"
#include "core/sky/sky_model.hpp"

namespace aerial {

constexpr int kEquivalenceDirections = 160;

struct AttenuationTurbidity {
  double turbidity = 0;
  double sigma = 0;       // σ of the model's T carried through the conversion's slope
  bool at_bound = false;  // the Preetham equivalent hit Preetham's domain bound
};

// Preetham T of the Hosek–Wilkie sky (T_hw, albedo, sun zenith). Checked (the Hosek–Wilkie domain).
AttenuationTurbidity preetham_equivalent(double hosek_turbidity, double ground_albedo,
                                         double sun_zenith_rad, double hosek_sigma = 0);

// attenuation_turbidity of an estimate: T itself for Preetham, preetham_equivalent (for the sun
// the estimate ended with) for Hosek–Wilkie.
AttenuationTurbidity attenuation_turbidity(SkyModel model, double turbidity, double sigma,
                                           double ground_albedo, const Direction& sun);

}  // namespace aerial
