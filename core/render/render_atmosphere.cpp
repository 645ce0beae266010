#include "core/render/render_atmosphere.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aerial {

std::shared_ptr<const RenderAtmosphere> make_render_atmosphere(GammaFunction gamma) {
  auto a = std::make_shared<RenderAtmosphere>();
  a->table = GammaTable(gamma);
  // 1 − Γ < kSkipHaze in every channel ⇔ min_c Γ_c > 1 − kSkipHaze.
  a->skip_distance_m =
      distance_where_gamma_falls_below(gamma, std::nextafter(1.0 - kSkipHaze, 2.0));
  a->gamma_exact = std::move(gamma);
  return a;
}

}  // namespace aerial
