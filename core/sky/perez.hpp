// Perez et al. (1993) all-weather luminance distribution with Preetham et al. (1999) turbidity
// coefficients (paper Sect. 2.2.1, Eq. 6; docs/equations.md §2):
//   F(θ, γ) = (1 + A·exp(B / cos θ)) · (1 + C·exp(D·γ) + E·cos²γ)
// θ: zenith angle of the view, γ: angle between view and sun.
//
// Coefficient table: the 4-digit values of Preetham's appendix (docs/equations.md §2). The authors'
// example code carries 5 digits (A_Y = 0.17872T − 1.46303); the difference moves F by ≤ 0.6 %.
//
// Domain: T ∈ [kSkyTurbidityMin, kSkyTurbidityMax], cos θ > 0. Below T ≈ 1.64 the first factor of
// F_Y is negative at the zenith (1 + A·e^B < 0), so 1.7 is the smallest T accepted. Views at or
// below the horizon would overflow exp(B / cos θ); callers reject them (perez_F clamps cos θ to
// kMinCosZenith so that it never returns inf or NaN).
#pragma once

#include <array>

#include "core/common/constants.h"  // the numeric constants: their one definition

namespace aerial {

constexpr double kSkyTurbidityMin = AERIAL_SKY_TURBIDITY_MIN;
constexpr double kSkyTurbidityMax = AERIAL_SKY_TURBIDITY_MAX;
constexpr double kMinCosZenith = 1e-3;  // ~89.94°: below, exp(B / cos θ) is clamped

struct PerezCoefficients {
  double A, B, C, D, E;
};

enum class PerezChannel { Y, x, y };

// Preetham's linear-in-T coefficients for one channel.
PerezCoefficients perez_coefficients(PerezChannel channel, double turbidity);

// F(θ, γ) from cos θ and γ (rad). cos θ is clamped to ≥ kMinCosZenith.
double perez_F(const PerezCoefficients& k, double cos_theta, double gamma_rad);

// ∂F/∂T for the Y channel (coefficients are linear in T), for analytic Jacobians.
double perez_F_dT(PerezChannel channel, double turbidity, double cos_theta, double gamma_rad);

}  // namespace aerial
