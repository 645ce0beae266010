// Occluder mask of a whole-sky camera: which pixels of its frames see the sky. Trees, buildings,
// masts, the housing's dark border and what lies outside the projection's field of view are not
// sky; clouds are (RANSAC rejects them in the fit, and they move, so a series sees the sky behind).
//
// Per frame, a pixel inside the projection, at or above min_elevation_rad, is sky-like unless
//  - it is dark and not blue: its luminance Y (linear, the frame's luminance weights) is below
//    dark_ratio times the sky's reference luminance at its zenith angle, and its blue is below
//    blue_ratio times max(red, green). A clear sky's darkest part, opposite the sun, is its bluest
//    (through a display-referred camera it can fall to a tenth of the circumsolar ring's
//    brightness), while trees, buildings and masts are grey, green or brown. The reference of a 1°
//    zenith ring is the largest 75th percentile of Y among the rings from 10° above it to 2° below
//    it: an upper quantile, so that occluders covering most of a low ring do not drag it down,
//    taken over a band, so that a ring hidden entirely by trees still gets the sky's brightness
//    just above them. A tree or a mast in daylight is one to two orders darker than the sky beside
//    it;
//  - it is vegetation: green above foliage_ratio times max(red, blue) (linear). A sky's green lies
//    near or between its red and its blue (Rayleigh ∝ λ⁻⁴, aerosols flatten it); the greenest sky
//    the Preetham model gives through an sRGB camera (T 10, high sun, white-green near the sun)
//    reaches 1.30, daylit foliage 1.7–2.
// A series (frames of one camera) keeps a pixel as sky when it is sky-like in at least
// min_sky_fraction of the frames: static occluders are never sky-like, while a cloud or a lens
// ghost passing over a pixel leaves it sky in the other frames. Last, the occluders are grown by
// margin_px pixels (the mixed pixels at a silhouette's edge are neither sky nor occluder).
// Frames larger than 512 pixels on their short side are classified on a grid of one pixel in
// step × step (step = short side / 512, rounded down), each grid pixel standing for its block: the
// occluders that matter to a fit are tens of pixels across, and the margin covers the block.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/camera/projection.hpp"
#include "core/common/image_view.hpp"
#include "core/estimate/sky_sampler.hpp"

namespace aerial {

struct SkyMaskOptions {
  double dark_ratio = 0.2;        // below this fraction of the ring's reference Y: not sky
  double foliage_ratio = 1.4;     // green above this times max(red, blue): not sky
  double blue_ratio = 1.1;        // a dark pixel whose blue is above this times max(red, green)
                                  // is still sky
  double min_sky_fraction = 0.5;  // a series: sky-like in at least this fraction of its frames
  int margin_px = 2;              // occluders grown by this many pixels
  double min_elevation_rad = 0;   // below: not sky
  std::array<double, 3> luminance_weights = SkySamplerOptions{}.luminance_weights;  // Rec. 709 Y
};

void validate_sky_mask_options(const SkyMaskOptions& o);

struct SkyMaskReport {
  std::int64_t view_pixels = 0;     // inside the projection and at or above min_elevation_rad
  std::int64_t sky_pixels = 0;      // kept as sky (after the margin)
  std::int64_t dark_pixels = 0;     // pixel-frames found dark (summed over the frames)
  std::int64_t foliage_pixels = 0;  // pixel-frames found green (summed over the frames)
};

// Writes mask (R8, the frames' size): 255 where the frames see the sky, 0 elsewhere. Every frame
// is a colour sky frame of the projection's size (check_sky_frame).
void compute_sky_mask(const std::vector<ImageView>& frames, const Projector& projector,
                      const SkyMaskOptions& options, const ImageView& mask,
                      SkyMaskReport* report = nullptr);

}  // namespace aerial
