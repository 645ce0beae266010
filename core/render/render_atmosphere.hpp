// What the CPU render kernels need to know about one atmosphere seen through one camera: the exact
// Γ_c(s) (Eq. 17), its float table, and the distance below which Eq. 16 changes nothing visible.
#pragma once

#include <algorithm>
#include <array>
#include <limits>
#include <memory>

#include "core/render/gamma_table.hpp"

namespace aerial {

// 1 − Γ_c below this in every channel changes a pixel by less than half of 1/1024 of the
// airlight–object difference, inside the error the renderer promises: such pixels are skipped.
constexpr double kSkipHaze = 1.0 / 2048.0;

struct RenderAtmosphere {
  GammaFunction gamma_exact;   // Eq. 17 in double precision (exact = 1 path)
  GammaTable table;            // interpolated float table (default path)
  double skip_distance_m = 0;  // largest s found with 1 − Γ_c(s) < kSkipHaze in every channel
};

// Tabulates gamma and finds the skip distance (bisection; Γ is non-increasing in s).
std::shared_ptr<const RenderAtmosphere> make_render_atmosphere(GammaFunction gamma);

// Largest distance (within 1e-6 relative) where min_c Γ_c(s) ≥ gamma_min, by bisection on a
// non-increasing Γ; +inf if Γ stays above gamma_min up to 1e12 m. Any callable s → array<double, 3>
// (a template, so the render calls allocate no std::function).
template <typename Gamma>
double distance_where_gamma_falls_below(const Gamma& gamma, double gamma_min) {
  auto above = [&](double s) {
    const std::array<double, 3> g = gamma(s);
    return std::min({g[0], g[1], g[2]}) >= gamma_min;
  };
  double hi = 1.0;
  while (above(hi)) {
    hi *= 2.0;
    if (hi > 1e12) return std::numeric_limits<double>::infinity();
  }
  double lo = 0.0;
  for (int it = 0; it < 80 && hi - lo > 1e-6 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (above(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace aerial
