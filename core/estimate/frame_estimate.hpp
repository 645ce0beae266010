// Turbidity from one sky frame: sample the sky (sky_sampler), fit (turbidity_estimator), and
// measure the airlight of the horizon band (airlight) — the whole of paper Sect. 3 for a frame.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/estimate/sky_sampler.hpp"
#include "core/estimate/turbidity_estimator.hpp"

namespace aerial {

struct FrameEstimate {
  TurbidityEstimate estimate;
  SkySamplerReport sampling;
  bool airlight_set = false;
  std::array<double, 3> airlight_rgb{0, 0, 0};
  std::string structure_note;  // why the sky has no usable structure (estimate_quality.hpp), or ""
};

constexpr double kAirlightBandRad = 10.0 * M_PI / 180.0;  // horizon band for the result's airlight
constexpr double kAirlightPercentile = 95.0;
constexpr int kAirlightSamples = 128;  // band pixels read for the result's airlight
// A fixed seed: the airlight is a property of the frame, the same whatever the run's seed.
constexpr std::uint64_t kAirlightSeed = 0xA1B1u;

// The result's airlight I∞,c of a frame (linear RGB, the frame's scale): the kAirlightPercentile
// per channel of kAirlightSamples band pixels below kAirlightBandRad drawn with kAirlightSeed
// (core/estimate/airlight.hpp). False when no band pixel is in view (or all are masked).
// profile: the pixels linearised through it (as the sampler's).
bool measure_frame_airlight(const ImageView& frame, const Projector& projector,
                            const ImageView* mask, std::array<double, 3>* airlight_rgb,
                            const CameraProfile* profile = nullptr);

// NoData (with the rejection counts in the message) when fewer than 3 sky samples survive.
FrameEstimate estimate_turbidity_frame(const ImageView& frame, const Projector& projector,
                                       const Direction& sun, const SkySamplerOptions& sampling,
                                       const TurbidityEstimateOptions& options);

}  // namespace aerial
