#include "core/estimate/frame_estimate.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"
#include "core/common/srgb.hpp"
#include "core/estimate/airlight.hpp"
#include "core/estimate/estimate_quality.hpp"
#include "core/sky/preetham.hpp"

namespace aerial {
namespace {

// 8-bit frames are display-referred: a camera's tone curve sits between them and luminance.
bool is_display_referred(const ImageView& frame) {
  return frame.format == PixelFormat::RGB8 || frame.format == PixelFormat::RGBA8 ||
         frame.format == PixelFormat::BGR8 || frame.format == PixelFormat::R8;
}

// Of the pixels drawn in the sky (in view, above the minimum elevation, not masked, away from the
// sun), a frame needs this share usable, and at most this share saturated, to give a T. Below,
// the usable pixels are the few a wrong exposure left (the sky's darkest or brightest corner, the
// horizon's glow): they span too little of the sky's shape and are the ones nearest a clip, where
// a tone curve is least known. Usable: in an 8-bit frame every channel's code in
// [kUsableCodeLow, kUsableCodeHigh] (near-black codes are mostly noise and the tone curve's toe,
// codes near 255 its shoulder; the sampler still fits the samples outside it); in a float frame
// every kept sample (a linearised bracket frame marks what no code measured as NaN).
constexpr double kMinUsableSkyFraction = 0.05;
constexpr double kMaxSaturatedSkyFraction = 0.90;
constexpr int kUsableCodeLow = 10, kUsableCodeHigh = 245;

std::size_t usable_samples(const ImageView& frame, const std::vector<SkySample>& samples) {
  if (is_float(frame.format)) return samples.size();
  // The linear values of the codes half a step outside the range: the samples' rgb are decoded.
  auto linear = [&](double code) {
    const double v = code / 255.0;
    return frame.transfer == Transfer::Srgb ? srgb_decode(v) : v;
  };
  const double lo = linear(kUsableCodeLow - 0.5), hi = linear(kUsableCodeHigh + 0.5);
  std::size_t n = 0;
  for (const SkySample& s : samples) {
    const auto [mn, mx] = std::minmax({s.rgb[0], s.rgb[1], s.rgb[2]});
    n += mn > lo && mx < hi;
  }
  return n;
}

void check_exposure(const ImageView& frame, const SkySamplerReport& r,
                    const std::vector<SkySample>& samples) {
  const double sky = static_cast<double>(samples.size() + r.saturated + r.dark + r.not_finite);
  const double usable_share = usable_samples(frame, samples) / sky;
  const double saturated_share = r.saturated / sky;
  auto percent = [](double share) { return std::round(1000 * share) / 10; };  // 0.1 % steps
  if (usable_share < kMinUsableSkyFraction || saturated_share > kMaxSaturatedSkyFraction)
    fail(ErrorKind::NoData, "sky: ", percent(usable_share), "% of the sky pixels drawn are usable",
         is_float(frame.format) ? "" : " (codes 10-245)", ", ", percent(saturated_share),
         "% saturated (dark ", percent(r.dark / sky), "%, not finite ", percent(r.not_finite / sky),
         "%, of ", static_cast<long long>(sky), "); a T needs at least ",
         percent(kMinUsableSkyFraction), "% usable and at most ", percent(kMaxSaturatedSkyFraction),
         "% saturated: the frame is exposed for something else");
}

}  // namespace

FrameEstimate estimate_turbidity_frame(const ImageView& frame, const Projector& projector,
                                       const Direction& sun, const SkySamplerOptions& sampling,
                                       const TurbidityEstimateOptions& options) {
  check_above_horizon(sun, "sun");
  validate_estimate_options(options);
  FrameEstimate out;
  TurbidityEstimateOptions o = options;
  // A camera profile's response replaces the fitted exponent: the frame is linear once through it.
  const bool known_response = sampling.profile && sampling.profile->has_response;
  if (o.response_mode == ResponseMode::Auto)
    o.response_mode = is_display_referred(frame) && !known_response ? ResponseMode::FitExponent
                                                                    : ResponseMode::Held;
  // The bloom and the tone curve's shoulder around a clipped sun belong to a camera whose response
  // is unknown; a frame with a known response (a calibrated camera, a render) keeps its unclipped
  // pixels there.
  SkySamplerOptions so = sampling;
  so.exclude_bloom = sampling.exclude_bloom && o.response_mode == ResponseMode::FitExponent;
  // The profile's saturation level is the camera's own: it replaces the sampler's default.
  if (sampling.profile && sampling.profile->has_saturation_level)
    so.saturation_level = sampling.profile->saturation_level;
  const std::vector<SkySample> samples = sample_sky(frame, projector, sun, so, &out.sampling);
  if (samples.size() < 3) {
    const SkySamplerReport& r = out.sampling;
    fail(ErrorKind::NoData, "sky: ", samples.size(), " usable sky samples of ",
         sampling.sample_count, " asked after ", r.draws, " draws (outside image circle ",
         r.outside, ", below ", "min elevation ", r.low, ", masked ", r.masked, ", near sun ",
         r.near_sun, ", saturated ", r.saturated, ", dark ", r.dark, ", not finite ", r.not_finite,
         ")");
  }
  check_exposure(frame, out.sampling, samples);
  std::vector<glm::dvec3> views(samples.size());
  std::vector<double> luminance(samples.size()), sigma(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    views[i] = samples[i].direction;
    luminance[i] = samples[i].luminance;
    sigma[i] = samples[i].luminance_sigma;
  }
  out.estimate = estimate_turbidity(views, luminance, sun, o, &sigma);
  out.structure_note = assess_sky_structure(views, luminance, &sigma, o, &out.estimate);
  if (measure_frame_airlight(frame, projector, sampling.mask, &out.airlight_rgb,
                             sampling.profile)) {
    out.airlight_set = true;
    out.estimate.flags |= kEstimateAirlightSet;
  }
  return out;
}

bool measure_frame_airlight(const ImageView& frame, const Projector& projector,
                            const ImageView* mask, std::array<double, 3>* airlight_rgb,
                            const CameraProfile* profile) {
  try {
    *airlight_rgb =
        estimate_airlight_through(frame, projector, kAirlightBandRad, kAirlightPercentile, mask,
                                  kAirlightSamples, kAirlightSeed, profile);
    return true;
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::NoData) throw;  // no horizon band in view: no airlight
    return false;
  }
}

}  // namespace aerial
