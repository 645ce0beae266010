// Render atmospheres for the render tests (render_image_test, render_kernels_test): deliberately
// non-physical Γ, different per channel, so a kernel that mixes up channels or lanes shows.
#pragma once

#include <array>
#include <cmath>

#include "core/render/render_atmosphere.hpp"

namespace aerial::render_test {

// Two exponentials per channel.
inline std::array<double, 3> synthetic(double s) {
  return {0.3 * std::exp(-2e-5 * s) + 0.7 * std::exp(-9e-5 * s),
          0.5 * std::exp(-4e-5 * s) + 0.5 * std::exp(-1.3e-4 * s),
          0.9 * std::exp(-7e-5 * s) + 0.1 * std::exp(-3e-3 * s)};
}
// A hazier one (transfer's destination).
inline std::array<double, 3> synthetic_thick(double s) {
  return {std::exp(-3e-4 * s), std::exp(-4e-4 * s), std::exp(-6e-4 * s)};
}

inline const RenderAtmosphere& thin() {
  static const auto a = make_render_atmosphere(synthetic);
  return *a;
}
inline const RenderAtmosphere& thick() {
  static const auto a = make_render_atmosphere(synthetic_thick);
  return *a;
}

}  // namespace aerial::render_test
