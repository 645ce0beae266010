// CPU rendering of aerial perspective over an image with a depth map (paper Sect. 2.4, 6.2.2;
// docs/equations.md §4): Eq. 16 (apply), its inverse (remove) and Eq. 18 (transfer between
// atmospheres).
//
// All three are one per-pixel, per-channel update  I' = B_c + (I − A_c)·K_c(s):
//   apply    (Eq. 16)  I = I0·Γ + I∞(1 − Γ):  A = B = I∞, K = Γ(s)
//   remove   (inverse) I0 = (I − I∞(1 − Γ))/Γ: A = B = I∞, K = 1/max(Γ(s), floor)
//   transfer (Eq. 18)  I = I1·I∞²Γ²/(I∞¹Γ¹) + I∞²(1 − Γ²/Γ¹) = I∞² + (I1 − I∞¹)·(I∞²/I∞¹)·Γ²/Γ¹:
//                      A = I∞¹, B = I∞², K = (I∞²/I∞¹)·min(Γ²(s)/Γ¹(s), 1/floor)
// (Γ²/Γ¹ ≤ 1 while the target is hazier; only a clearer target divides by a vanishing Γ¹.)
// Pixel values are linear: 8-bit sRGB is decoded through a 256-entry table and re-encoded exactly
// (srgb_codec.hpp); float images must be linear. remove and transfer clamp results below 0 to 0.
//
// Depth is R32F metres; 0 and +inf mean no geometry, NaN and negative values are errors. A pixel
// is processed only where it has geometry, the mask (R8, optional) is non-zero, and s is beyond
// skip_distance_m (1 − Γ < 1/2048 in every channel nearer than that; transfer skips only when the
// two airlights are equal, since otherwise Eq. 18 rescales even the nearest pixel). Every other
// pixel is left bit-identical (copied when dst is not src). Rows and columns outside the bounding
// box of the processed pixels are not visited (or only copied). The depth map is scanned once
// before anything is written, so a bad depth value leaves dst untouched.
#pragma once

#include <array>
#include <cstdint>

#include "core/atmosphere/atmosphere.hpp"
#include "core/common/image_view.hpp"
#include "core/render/render_atmosphere.hpp"

namespace aerial {

enum class RenderOp { Apply = 0, Remove = 1, Transfer = 2 };

struct RenderOptions {
  bool exact = false;    // Γ per pixel from Eq. 17 (double) instead of the float table
  int thread_count = 0;  // 0: the context's
  std::array<double, 3> airlight_rgb{1.0, 1.0, 1.0};  // I∞ (transfer: the source's I∞¹)
  // Optional airlight ring: ring_count × RGB, sector k centred at azimuth 2πk/ring_count,
  // linearly interpolated between sector centres by the R32F view_azimuth (rad) of each pixel.
  const float* airlight_ring_rgb = nullptr;
  int airlight_ring_count = 0;
  const ImageView* view_azimuth = nullptr;
  const ImageView* mask = nullptr;  // R8, 0 = leave the pixel alone
  double remove_gamma_floor = 0.05;  // remove: Γ clamped to ≥ this; transfer: Γ²/Γ¹ to ≤ 1/this
  bool fail_below_floor = false;  // true: a pixel the clamp would touch is an OutOfDomain error
  std::array<double, 3> target_airlight_rgb{1.0, 1.0, 1.0};  // transfer: I∞²
};

struct RenderReport {
  std::int64_t pixels_processed = 0;
  std::int64_t pixels_skipped = 0;  // no geometry, masked, nearer than skip_distance_m
  double skip_distance_m = 0.0;
  std::int64_t pixels_below_floor = 0;  // remove, transfer: pixels beyond the clamp's distance
  // remove, transfer (float images): pixels with a channel whose result exceeds FLT_MAX, written
  // as FLT_MAX (render_plan.hpp, overflow_lane)
  std::int64_t pixels_overflowed = 0;
};

// Context-free form: atmospheres as RenderAtmosphere (to is used by Transfer only).
RenderReport render_aerial_perspective(RenderOp op, const RenderAtmosphere& from,
                                       const RenderAtmosphere* to, const ImageView& src,
                                       const ImageView& depth, const ImageView& dst,
                                       const RenderOptions& options, int thread_count);

}  // namespace aerial
