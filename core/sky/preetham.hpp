// Preetham, Shirley, Smits (1999) analytic sky: zenith luminance and chromaticity, and the sky
// colour in any direction through the Perez distribution (paper Eq. 6; docs/equations.md §2).
#pragma once

#include <array>

#include "core/common/direction.hpp"

namespace aerial {

// Throws OutOfDomain for T outside [kSkyTurbidityMin, kSkyTurbidityMax] or a direction at or below
// the horizon (θ ≥ π/2), InvalidArgument for non-finite input. `what` names the argument.
void check_sky_turbidity(double turbidity, const char* what = "turbidity");
void check_above_horizon(const Direction& d, const char* what);

// Y_z in cd/m² (Preetham's formula gives kcd/m²; ×1000 here). Throws OutOfDomain where the fit
// turns non-positive (high T with a low sun).
double zenith_luminance_cd_per_m2(double turbidity, double sun_zenith_rad);

// (x_z, y_z) with the 5-digit matrices of docs/equations.md §2. Check: (0.26673, 0.27718) at T = 2,
// θ_s = 0.
std::array<double, 2> zenith_chromaticity(double turbidity, double sun_zenith_rad);

// Zenith colour (x_z, y_z, Y_z in cd/m²). Checked: T in the domain, the sun above the horizon.
std::array<double, 3> zenith_xyY(double turbidity, double sun_zenith_rad);

// Y(view)/Y(reference) = F(θ,γ)/F(θ_ref,γ_ref) (Eq. 6 and 9; Y_z cancels). No domain checks: the
// estimator's inner loop calls it; the caller checks once.
double luminance_ratio_unchecked(double turbidity, const Direction& sun, const Direction& view,
                                 const Direction& reference);

// Checked: T in the domain, sun and both directions above the horizon.
double luminance_ratio(double turbidity, const Direction& sun, const Direction& view,
                       const Direction& reference);

// Sky colour in a view direction: x, y, Y (cd/m²). Checked.
std::array<double, 3> sky_xyY(double turbidity, const Direction& sun, const Direction& view);

// xyY → XYZ (same unit as Y).
std::array<double, 3> xyY_to_XYZ(const std::array<double, 3>& xyY);

}  // namespace aerial
