// Turbidity estimation (paper Sect. 3): sky samples → T, σ_T and a report, with RANSAC for clouds,
// for either sky model (Preetham, the paper's; Hosek–Wilkie). The pipeline, in order:
//
// 1. Sun search (refine_sun): suns on a 5° grid over the cap of radius sun_search_rad around the
//    given one (azimuth only: 2.5° steps along the azimuth), each scored by the coarse scan's
//    lowest mean squared log residual (scale and T eliminated; 12 turbidities); LM starts from the
//    best. A measured sky can sit 7–17° from the sun computed from time and place (data/kider),
//    beyond the reach of LM from the given sun.
// 2. Circumsolar samples (within circumsolar_rad of that sun) are left out when the sky shows
//    model error beyond its noise (a clean fit of every sample has σ_model, step 3, above the
//    median σ_log; always when the noise is unknown, e.g. explicit samples). Both models are worst
//    there on real skies (Kider et al. 2014; docs/sky_models.md: Preetham misses them by a factor
//    2.3), cameras flare and clip there, and a small error in the sun's direction changes those
//    samples most. On a sky the model fits to within its noise they are the most informative
//    samples, so they stay.
// 3. Clean fit on log luminance (turbidity_fit.hpp), then the model-error scale σ_model: the
//    residuals' robust spread beyond the input's own noise, from the median of r_i²/(σ_log,i² +
//    σ_model²) = 0.455 (the median of χ²₁), so up to half the samples may be clouds. Weights become
//    1/√(σ_log,i² + σ_model²) and the fit is redone: on model skies σ_model ≈ 0 and the 8-bit
//    quantisation weights stay; on real skies the 10–20 % shape misfit dominates and every
//    direction counts the same, instead of the darkest codes counting most.
// 4. Outliers: |r_i| > τ_i = max(ransac_threshold, 3·√(σ_log,i² + σ_model²)). Auto runs RANSAC
//    only when more than max(2, N/50) samples of the clean fit are outliers against the input's
//    own noise (τ_i with σ_model = 0: a contaminated fit inflates σ_model). RANSAC: fit random
//    4-sample subsets (two unknowns T and a, two spare samples against degenerate fits), score each
//    by the median of r_i²/σ_log,i² (least median of squares: no threshold needed while the scale
//    is unknown), keep the best, estimate its σ_model, refit on its consensus set until the set is
//    stable (at most 8 refits, σ_model and the inliers re-selected after each; the sun refined in
//    the last). The final fit is the least-squares fit of the inliers, i.e. a truncated quadratic
//    loss at τ.
// 5. Report: residual RMS (log) over the inliers, inlier fraction, bound, how far the sun moved;
//    a poor fit is flagged (kEstimatePoorFit and the reason), never silently "converged".
//    σ_T is the larger of the fit's curvature σ (which assumes independent residuals) and a
//    delete-one-sector jackknife over kJackknifeSectors parts of the sky: a real sky's residuals
//    (thin cirrus, haze layers, the model's misfit, a camera's vignetting) are correlated across
//    it, so the samples are worth far fewer independent ones than their count, and only a
//    resampling by region sees that. On a model sky with independent noise the two agree.
//    Flags also mark T within one σ of a bound, T and the response exponent not separable, and a
//    sky whose structure points to a sun far from the fitted one (a wrong sun or projection): the
//    inliers are scanned for suns on a kSunCheckStepRad grid over the whole sky, each with T and
//    the linear unknowns eliminated as in the sun search.
// 6. attenuation_turbidity: the T that drives Γ (Eq. 17 is defined through Preetham's T). Equal to
//    T for Preetham; for Hosek–Wilkie the Preetham T of the same sky (attenuation_turbidity.hpp).
#pragma once

#include <cstdint>
#include <vector>

#include "core/common/constants.h"  // the numeric constants: their one definition
#include "core/common/direction.hpp"
#include "core/estimate/turbidity_fit.hpp"
#include "core/sky/sky_model.hpp"

namespace aerial {

enum class RobustMode { Auto = 0, Off = 1, Ransac = 2 };
// How the frame's values relate to luminance (turbidity_fit.hpp, "Camera response"). Auto: fitted
// for display-referred frames (8-bit), held at 1 for linear ones (float frames, explicit samples).
enum class ResponseMode { Auto = 0, Held = 1, FitExponent = 2 };

// The C ABI's AERIAL_ESTIMATE_* flags (core/common/constants.h, their one definition).
constexpr std::uint32_t kEstimateRansacSkipped = AERIAL_ESTIMATE_RANSAC_SKIPPED;
constexpr std::uint32_t kEstimateRansacUsed = AERIAL_ESTIMATE_RANSAC_USED;
constexpr std::uint32_t kEstimateSunRefined = AERIAL_ESTIMATE_SUN_REFINED;
constexpr std::uint32_t kEstimateAtBound = AERIAL_ESTIMATE_AT_BOUND;
constexpr std::uint32_t kEstimateAirlightSet = AERIAL_ESTIMATE_AIRLIGHT_SET;
// any of the three below, or at bound
constexpr std::uint32_t kEstimatePoorFit = AERIAL_ESTIMATE_POOR_FIT;
// residual RMS > poor_fit_residual_rms
constexpr std::uint32_t kEstimateHighResidual = AERIAL_ESTIMATE_HIGH_RESIDUAL;
// inlier fraction < poor_fit_inlier_fraction
constexpr std::uint32_t kEstimateFewInliers = AERIAL_ESTIMATE_FEW_INLIERS;
// refined sun > poor_fit_sun_moved_rad away
constexpr std::uint32_t kEstimateSunMoved = AERIAL_ESTIMATE_SUN_MOVED;
constexpr std::uint32_t kEstimateResponseFitted = AERIAL_ESTIMATE_RESPONSE_FITTED;
constexpr std::uint32_t kEstimateNotSeparable = AERIAL_ESTIMATE_NOT_SEPARABLE;
constexpr std::uint32_t kEstimateNearBound = AERIAL_ESTIMATE_NEAR_BOUND;
constexpr std::uint32_t kEstimateSunMismatch = AERIAL_ESTIMATE_SUN_MISMATCH;
constexpr double kResponseSeparableCorrelation = AERIAL_RESPONSE_SEPARABLE_CORRELATION;
constexpr double kSunMismatchCostRatio = AERIAL_SUN_MISMATCH_COST_RATIO;

constexpr double kDegree = M_PI / 180.0;

struct TurbidityEstimateOptions {
  SkyModel sky_model = SkyModel::Preetham;
  double ground_albedo = kDefaultGroundAlbedo;  // Hosek–Wilkie only
  RobustMode robust_mode = RobustMode::Auto;
  int ransac_iterations = 50;
  double ransac_threshold = 0.05;  // smallest inlier threshold on |log residual| (≈ relative)
  bool refine_sun = false;
  bool refine_sun_zenith = true;  // false: azimuth only (a sun from time and place has a right
                                  // elevation; a camera's heading error moves only the azimuth)
  double sun_search_rad = 25 * kDegree;   // half-width of the coarse azimuth search (refine_sun)
  double circumsolar_rad = 10 * kDegree;  // samples this close to the sun are not fitted
  double turbidity_min = 0;               // 0: the sky model's lower bound
  double turbidity_max = 0;               // 0: the sky model's upper bound
  // Poor-fit thresholds. Residual RMS (log): the clear measured morning of data/kider fits both
  // models with 0.09–0.14, so 0.2 leaves 40 % margin; a model sky fitted with a sun 40–60° off
  // gives 0.15–0.3. Inliers: RANSAC keeping fewer than half the samples means the "outliers" are
  // the sky. Sun: the measured sky sits up to 17° from the computed sun; 20° is beyond that.
  double poor_fit_residual_rms = 0.2;
  double poor_fit_inlier_fraction = 0.5;
  double poor_fit_sun_moved_rad = 20 * kDegree;
  ResponseMode response_mode = ResponseMode::Auto;     // estimate_turbidity reads Auto as Held
  double response_exponent = kLinearResponseExponent;  // p when held
  std::uint64_t seed = 1;
};

struct TurbidityEstimate {
  SkyModel sky_model = SkyModel::Preetham;
  double ground_albedo = 0;
  double turbidity = 0;  // the sky model's own T
  double turbidity_sigma = 0;
  double attenuation_turbidity = 0;  // the T that drives Γ, LUTs and apply (Preetham's)
  double attenuation_turbidity_sigma = 0;
  FitTermination termination = FitTermination::Failure;
  int iterations = 0;
  double initial_cost = 0;
  double final_cost = 0;
  int samples_used = 0;          // samples given (frame: the sampler's)
  int circumsolar_excluded = 0;  // of those, left out within circumsolar_rad of the sun
  int inliers = 0;               // of the fitted ones (samples_used − circumsolar_excluded)
  bool robust_used = false;
  double residual_rms = 0;                             // RMS log residual over the inliers
  double model_sigma = 0;                              // σ_model of step 3
  double response_exponent = kLinearResponseExponent;  // p, fitted or held
  double response_exponent_sigma = 0;                  // its 1σ (0 when held)
  double turbidity_response_correlation = 0;           // corr(T, p) (0 when p is held)
  double turbidity_sigma_fit = 0;  // σ_T from the fit's curvature alone (independent residuals)
  double turbidity_sigma_sky =
      0;  // σ_T from the sector jackknife (residuals correlated in the sky)
  double sun_mismatch_cost_ratio = 1;  // best far sun's mean squared residual / the fitted sun's
  std::uint32_t flags = 0;
  Direction sun;
};

// Validates options (InvalidArgument/OutOfDomain naming the field) and the sun (OutOfDomain below
// the horizon). NoData when fewer than 3 samples. views: unit vectors above the horizon; luminance
// finite and > 0 (checked; InvalidArgument naming the index otherwise). luminance_sigma (optional,
// same length, finite and > 0) is each sample's noise σ_i (the frame sampler's quantisation σ).
TurbidityEstimate estimate_turbidity(const std::vector<glm::dvec3>& views,
                                     const std::vector<double>& luminance, const Direction& sun,
                                     const TurbidityEstimateOptions& options,
                                     const std::vector<double>* luminance_sigma = nullptr);

void validate_estimate_options(const TurbidityEstimateOptions& options);

// The bounds the fit uses: the options' bounds with 0 replaced by the model's domain.
double effective_turbidity_min(const TurbidityEstimateOptions& options);
double effective_turbidity_max(const TurbidityEstimateOptions& options);

}  // namespace aerial
