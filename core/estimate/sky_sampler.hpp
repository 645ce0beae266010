// Sky sampler (paper Sect. 3): N random sky pixels of a frame with their directions and linear
// luminance Y, the image side of Eq. 9. It reads only the pixels it draws (no whole-frame
// conversion) and is deterministic for a seed.
//
// A drawn pixel is kept when it is inside the projection's image circle/domain, at least
// min_elevation_rad above the horizon, inside the optional mask (R8, non-zero = sky), more than
// sun_exclusion_rad from the sun, not saturated (8-bit frames: any channel code/255 ≥
// saturation_level; float frames are taken as unclipped HDR), finite, and not dark (Y ≤ dark_level,
// Y in the frame's linear units: 0–1 for 8-bit). With a camera profile a pixel is linearised
// through it instead (SkySamplerOptions::profile). Without one, 8-bit sRGB is decoded with the IEC
// 61966-2-1 curve; Y = w·(R, G, B) with the caller's luminance weights (Rec.709 by default).
//
// The sun's bloom (exclude_bloom, 8-bit frames; the frame estimate sets it for frames whose
// response is fitted): a camera that clips the sun clips a disc around
// it many times the sun's size (the bloom, and a sky bright enough to clip one channel), and the
// pixels just outside sit on the shoulder of its tone curve, which no power-law response follows.
// The sampler measures that disc on the frame before it draws: on rings of kBloomRingRad about the
// sun it counts the saturated pixels, and from the sun outwards the first ring where fewer than
// kBloomSaturatedFraction of them clip ends the bloom. Pixels within that radius are left out like
// those within sun_exclusion_rad (the larger of the two applies).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/camera/camera_profile.hpp"
#include "core/camera/projection.hpp"
#include "core/common/direction.hpp"
#include "core/common/image_view.hpp"
#include "core/common/sky_frame.hpp"  // check_sky_frame, read_linear_rgb

namespace aerial {

struct SkySample {
  glm::dvec3 direction;       // unit vector, world frame
  double luminance;           // linear Y (frame units)
  double luminance_sigma;     // σ of Y from the frame's quantisation: 8-bit, the code step decoded
                              // (/√12); float, float32 rounding (relative 2^-24)
  std::array<double, 3> rgb;  // linear RGB
};

// Largest |luminance weight| accepted: the weights are a luminance matrix row, of order 1 (683 for
// photometric units); far beyond, w·RGB and the quantisation σ of Y (w² terms) leave double's
// range.
constexpr double kMaxLuminanceWeight = 1e6;

struct SkySamplerOptions {
  int sample_count = 100;
  std::uint64_t seed = 1;
  double min_elevation_rad = 5.0 * M_PI / 180.0;
  double sun_exclusion_rad = 5.0 * M_PI / 180.0;
  double saturation_level = 0.98;
  double dark_level = 0.002;
  std::array<double, 3> luminance_weights{0.2126, 0.7152, 0.0722};
  const ImageView* mask = nullptr;
  bool exclude_bloom = true;
  // A camera profile (core/camera/camera_profile.hpp): each drawn pixel is linearised through it
  // (black level, inverse response per channel, vignetting division) instead of the frame's
  // transfer decode; a float channel at or above its saturation level counts as saturated (8-bit:
  // saturation_level above, which the caller sets from the profile). nullptr: the frame's transfer.
  const CameraProfile* profile = nullptr;
};

constexpr double kBloomRingRad = M_PI / 180.0;        // ring width of the bloom profile
constexpr double kBloomMaxRad = 60.0 * M_PI / 180.0;  // the profile's reach
constexpr int kBloomRingPixels = 90;                  // pixels read per ring
// Fraction of a ring's pixels that clip below which the bloom has ended: a ring of clear sky
// outside the bloom has none; 5 % allows a few clipped specks (a lens ghost, an aircraft).
constexpr double kBloomSaturatedFraction = 0.05;

// The bloom radius of an 8-bit frame (0 when no ring next to the sun clips, or the sun is out of
// view): see the header comment. saturation_code as the sampler's.
double bloom_radius(const ImageView& frame, const Projector& projector, const glm::dvec3& sun,
                    int saturation_code);

// Why drawn pixels were rejected (counts), for the report.
struct SkySamplerReport {
  long long draws = 0;
  long long outside = 0, low = 0, masked = 0, near_sun = 0, saturated = 0, dark = 0, not_finite = 0;
  double bloom_rad = 0;  // the bloom radius measured (exclude_bloom), 0 when none
};

// Bounds on the work one call may do: sample_count ≤ 100000, and at most
// min(1000·N + 100000, 4·10^6) draws, so any frame (an all-black one keeps nothing) returns within
// about a second.
constexpr int kMaxSampleCount = 100000;
constexpr long long kMaxSampleDraws = 4000000;

// Validates the options (InvalidArgument naming the field; sample_count in [1, kMaxSampleCount]).
// Draws until sample_count pixels are kept or the draw budget above is spent, whichever first;
// returns what it kept (possibly fewer than asked; the estimator decides whether that is enough).
std::vector<SkySample> sample_sky(const ImageView& frame, const Projector& projector,
                                  const Direction& sun, const SkySamplerOptions& options,
                                  SkySamplerReport* report = nullptr);

}  // namespace aerial
