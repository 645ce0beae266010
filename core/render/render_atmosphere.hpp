// What the CPU render kernels need to know about one atmosphere seen through one camera: the exact
// Γ_c(s) (Eq. 17), its float table, and the distance below which Eq. 16 changes nothing visible.
#pragma once

#include <memory>

#include "core/render/gamma_table.hpp"

namespace aerial {

// 1 − Γ_c below this in every channel changes a pixel by less than half of 1/1024 of the
// airlight–object difference, inside the error the renderer promises: such pixels are skipped.
constexpr double kSkipHaze = 1.0 / 2048.0;

struct RenderAtmosphere {
  GammaFunction gamma_exact;  // Eq. 17 in double precision (exact = 1 path)
  GammaTable table;           // interpolated float table (default path)
  double skip_distance_m = 0; // largest s found with 1 − Γ_c(s) < kSkipHaze in every channel
};

// Tabulates gamma and finds the skip distance (bisection; Γ is non-increasing in s).
std::shared_ptr<const RenderAtmosphere> make_render_atmosphere(GammaFunction gamma);

// Largest distance (within 1e-6 relative) where min_c Γ_c(s) ≥ gamma_min, by bisection on a
// non-increasing Γ; +inf if Γ stays above gamma_min up to 1e12 m.
double distance_where_gamma_falls_below(const GammaFunction& gamma, double gamma_min);

}  // namespace aerial
