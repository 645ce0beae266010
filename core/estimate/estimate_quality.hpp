// Does a sky carry the structure a turbidity fit needs? A fit always returns
// some T; on a sky without usable structure that T is the model's flattest shape (a uniform grey
// sky gives T ≈ 20), or whatever a handful of pixels fit exactly (a 2×2 frame gives σ ≈ 1e-11).
// This check runs after the fit and marks such results instead of letting them read "converged":
//
//   too few distinct directions: fewer than 4 per fitted parameter (T and the scale; + the sun's
//     azimuth and zenith when refined) — the residuals vanish and σ_T claims a precision the
//     data cannot give;
//   no luminance spread beyond the noise: the variance of log Y over the samples is within
//     (2·σ_log)² of the samples' own noise (a uniform sky), or exactly 0;
//   no spatial coherence: neighbouring sample directions differ in log Y about as much as any two
//     (mean squared nearest-neighbour difference ≥ 0.6 · 2·variance, noise removed): per-pixel
//     noise, which RANSAC can still fit on a lucky subset. (Not the model's explained variance:
//     a real sky fitted with a wrong sun explains little and is HIGH_RESIDUAL, not structureless);
//   σ_T not finite or wider than the turbidity bounds (the fit's curvature in T is ~0).
//
// Such a result gets kEstimateNoStructure | kEstimatePoorFit, σ_T = σ of the attenuation T = +inf
// (σ is defined as infinite where the curvature gives no bound), and termination NoConvergence.
// Skies that carry structure (model skies, clouds, the measured skies of data/kider) are untouched.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/direction.hpp"
#include "core/estimate/turbidity_estimator.hpp"

namespace aerial {

// AERIAL_ESTIMATE_NO_STRUCTURE: core/common/constants.h
constexpr std::uint32_t kEstimateNoStructure = AERIAL_ESTIMATE_NO_STRUCTURE;

constexpr int kMinDirectionsPerParameter = 4;
// Relative noise assumed for samples given without σ (explicit samples): a spread of log luminance
// below 2·1e-6 is a uniform sky.
constexpr double kUnknownNoiseRelative = 1e-6;
constexpr double kNoiseSpreadFactor = 2.0;  // log-Y spread within 2σ of the noise: uniform
constexpr double kMaxIncoherence = 0.6;     // nearest-neighbour log-Y differences vs the spread

// Marks `e` as above when the samples carry no usable structure; returns the reason ("" when the
// sky has structure). luminance_sigma as for estimate_turbidity (may be null).
std::string assess_sky_structure(const std::vector<glm::dvec3>& views,
                                 const std::vector<double>& luminance,
                                 const std::vector<double>* luminance_sigma,
                                 const TurbidityEstimateOptions& options, TurbidityEstimate* e);

}  // namespace aerial
