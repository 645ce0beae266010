#include "core/atmosphere/optical_depth.hpp"

#include <cmath>

namespace aerial {

// s_eff = H·(1 − exp(−s·sin α/H))/sin α = s·(−expm1(−x)/x), x = s·sin α/H. The second form is
// exact for x → 0 (horizontal path: s_eff = s). x is floored at −600 (looking steeply down over
// hundreds of km) so exp stays finite; such paths have Γ = 0 anyway.
double effective_path_m(double distance_m, double sin_elevation, double scale_height_m) {
  double x = distance_m * sin_elevation / scale_height_m;
  if (std::fabs(x) < 1e-12) return distance_m;
  if (x < -600.0) x = -600.0;  // s_eff stays finite (< 1e270 for s ≤ 1e8 m)
  return distance_m * (-std::expm1(-x) / x);
}

}  // namespace aerial
