#include "core/render/render_atmosphere.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aerial {

double distance_where_gamma_falls_below(const GammaFunction& gamma, double gamma_min) {
  auto above = [&](double s) {
    const auto g = gamma(s);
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

std::shared_ptr<const RenderAtmosphere> make_render_atmosphere(GammaFunction gamma) {
  auto a = std::make_shared<RenderAtmosphere>();
  a->table = GammaTable(gamma);
  // 1 − Γ < kSkipHaze in every channel ⇔ min_c Γ_c > 1 − kSkipHaze.
  a->skip_distance_m = distance_where_gamma_falls_below(gamma, std::nextafter(1.0 - kSkipHaze, 2.0));
  a->gamma_exact = std::move(gamma);
  return a;
}

}  // namespace aerial
