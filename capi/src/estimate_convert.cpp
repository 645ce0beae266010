#include "capi/src/estimate_convert.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/common/validate.hpp"
#include "core/estimate/estimate_quality.hpp"
#include "core/sky/preetham.hpp"
#include "core/sky/sky_model.hpp"

namespace aerial::capi {

static_assert(AERIAL_SKY_MODEL_PREETHAM == static_cast<int>(SkyModel::Preetham));
static_assert(AERIAL_SKY_MODEL_HOSEK_WILKIE == static_cast<int>(SkyModel::HosekWilkie));
static_assert(AERIAL_HOSEK_TURBIDITY_MIN == kHosekTurbidityMin);
static_assert(AERIAL_HOSEK_TURBIDITY_MAX == kHosekTurbidityMax);
static_assert(AERIAL_DEFAULT_GROUND_ALBEDO == kDefaultGroundAlbedo);
static_assert(AERIAL_SKY_TURBIDITY_MIN == kSkyTurbidityMin);
static_assert(AERIAL_SKY_TURBIDITY_MAX == kSkyTurbidityMax);
static_assert(AERIAL_ESTIMATE_RANSAC_SKIPPED == kEstimateRansacSkipped);
static_assert(AERIAL_ESTIMATE_RANSAC_USED == kEstimateRansacUsed);
static_assert(AERIAL_ESTIMATE_SUN_REFINED == kEstimateSunRefined);
static_assert(AERIAL_ESTIMATE_AT_BOUND == kEstimateAtBound);
static_assert(AERIAL_ESTIMATE_AIRLIGHT_SET == kEstimateAirlightSet);
static_assert(AERIAL_ESTIMATE_POOR_FIT == kEstimatePoorFit);
static_assert(AERIAL_ESTIMATE_HIGH_RESIDUAL == kEstimateHighResidual);
static_assert(AERIAL_ESTIMATE_FEW_INLIERS == kEstimateFewInliers);
static_assert(AERIAL_ESTIMATE_SUN_MOVED == kEstimateSunMoved);
static_assert(AERIAL_ESTIMATE_NO_STRUCTURE == kEstimateNoStructure);
static_assert(AERIAL_ROBUST_AUTO == static_cast<int>(RobustMode::Auto));
static_assert(AERIAL_ROBUST_OFF == static_cast<int>(RobustMode::Off));
static_assert(AERIAL_ROBUST_RANSAC == static_cast<int>(RobustMode::Ransac));

aerial_estimate_options estimate_options_defaults() {
  constexpr double kDeg = M_PI / 180.0;
  aerial_estimate_options o;
  std::memset(&o, 0, sizeof o);
  o.struct_size = sizeof o;
  o.sample_count = 100;
  o.seed = 1;
  o.robust_mode = AERIAL_ROBUST_AUTO;
  o.ransac_iterations = 50;
  o.ransac_threshold = 0.05;
  o.refine_sun = 0;
  o.min_elevation_rad = 5 * kDeg;
  o.sun_exclusion_rad = 5 * kDeg;
  o.saturation_level = 0.98;
  o.dark_level = 0.002;
  o.turbidity_min = 0;  // the sky model's bounds
  o.turbidity_max = 0;
  o.luminance_weights[0] = 0.2126;
  o.luminance_weights[1] = 0.7152;
  o.luminance_weights[2] = 0.0722;
  o.sky_mask = nullptr;
  const TurbidityEstimateOptions core;  // core's defaults are the ABI's
  o.sky_model = static_cast<int32_t>(core.sky_model);
  o.ground_albedo = core.ground_albedo;
  o.sun_search_rad = core.sun_search_rad;
  o.circumsolar_rad = core.circumsolar_rad;
  o.poor_fit_residual_rms = core.poor_fit_residual_rms;
  o.poor_fit_inlier_fraction = core.poor_fit_inlier_fraction;
  o.poor_fit_sun_moved_rad = core.poor_fit_sun_moved_rad;
  return o;
}

aerial_estimate_result estimate_result_defaults() {
  aerial_estimate_result r;
  std::memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  r.termination = AERIAL_TERMINATION_FAILURE;
  return r;
}

aerial_estimate_options read_estimate_options(const aerial_estimate_options* options) {
  if (options == nullptr) return estimate_options_defaults();
  check_struct(options, "options");
  return read_struct(options, estimate_options_defaults());
}

TurbidityEstimateOptions to_core_estimate_options(const aerial_estimate_options& o) {
  if (o.robust_mode < 0 || o.robust_mode > 2)
    fail(ErrorKind::InvalidArgument, "options->robust_mode = ", o.robust_mode,
         ": expected AERIAL_ROBUST_AUTO (0), _OFF (1) or _RANSAC (2)");
  TurbidityEstimateOptions c;
  c.robust_mode = static_cast<RobustMode>(o.robust_mode);
  c.ransac_iterations = o.ransac_iterations;
  c.ransac_threshold = o.ransac_threshold;
  if (o.refine_sun < AERIAL_REFINE_SUN_OFF || o.refine_sun > AERIAL_REFINE_SUN_AZIMUTH)
    fail(ErrorKind::InvalidArgument, "options->refine_sun = ", o.refine_sun,
         ": expected AERIAL_REFINE_SUN_OFF (0), _FULL (1) or _AZIMUTH (2)");
  c.refine_sun = o.refine_sun != AERIAL_REFINE_SUN_OFF;
  c.refine_sun_zenith = o.refine_sun != AERIAL_REFINE_SUN_AZIMUTH;
  c.turbidity_min = o.turbidity_min;
  c.turbidity_max = o.turbidity_max;
  c.seed = o.seed;
  if (o.sky_model != AERIAL_SKY_MODEL_PREETHAM && o.sky_model != AERIAL_SKY_MODEL_HOSEK_WILKIE)
    fail(ErrorKind::InvalidArgument, "options->sky_model = ", o.sky_model,
         ": expected AERIAL_SKY_MODEL_PREETHAM (0) or AERIAL_SKY_MODEL_HOSEK_WILKIE (1)");
  c.sky_model = static_cast<SkyModel>(o.sky_model);
  c.ground_albedo = o.ground_albedo;
  c.sun_search_rad = o.sun_search_rad;
  c.circumsolar_rad = o.circumsolar_rad;
  c.poor_fit_residual_rms = o.poor_fit_residual_rms;
  c.poor_fit_inlier_fraction = o.poor_fit_inlier_fraction;
  c.poor_fit_sun_moved_rad = o.poor_fit_sun_moved_rad;
  validate_estimate_options(c);
  return c;
}

SkySamplerOptions to_core_sampler_options(const aerial_estimate_options& o,
                                          ImageView* mask_storage) {
  SkySamplerOptions so;
  so.sample_count = o.sample_count;
  so.seed = o.seed;
  so.min_elevation_rad = o.min_elevation_rad;
  so.sun_exclusion_rad = o.sun_exclusion_rad;
  // code/255 ≥ level: any level above 1 rejects no code, any below 0 every code. Clamped to
  // [-1, 2] (same meaning) so that the sampler's integer code threshold cannot overflow (≥ 8.4e6
  // wrapped to a negative code: every sample "saturated").
  so.saturation_level = std::isfinite(o.saturation_level)
                            ? std::min(std::max(o.saturation_level, -1.0), 2.0)
                            : o.saturation_level;
  so.dark_level = o.dark_level;
  for (int c = 0; c < 3; ++c) so.luminance_weights[c] = o.luminance_weights[c];
  if (o.sky_mask) {
    *mask_storage = to_core_image(o.sky_mask, "options->sky_mask");
    so.mask = mask_storage;
  }
  return so;
}

Direction to_core_sun(aerial_direction sun) {
  require_finite(sun.zenith_rad, "sun.zenith_rad");
  require_finite(sun.azimuth_rad, "sun.azimuth_rad");
  const Direction d{sun.zenith_rad, sun.azimuth_rad};
  check_above_horizon(d, "sun");
  return d;
}

aerial_estimate_result to_public_result(const TurbidityEstimate& e,
                                        const std::array<double, 3>* airlight) {
  aerial_estimate_result r = estimate_result_defaults();
  r.turbidity = e.turbidity;
  r.turbidity_sigma = e.turbidity_sigma;
  r.termination = static_cast<int32_t>(e.termination);
  r.iterations = e.iterations;
  r.initial_cost = e.initial_cost;
  r.final_cost = e.final_cost;
  r.samples_used = e.samples_used;
  r.inliers = e.inliers;
  r.robust_used = e.robust_used ? 1 : 0;
  r.flags = e.flags;
  r.sun.zenith_rad = e.sun.zenith_rad;
  r.sun.azimuth_rad = e.sun.azimuth_rad;
  if (airlight)
    for (int c = 0; c < 3; ++c) r.airlight_rgb[c] = (*airlight)[c];
  r.sky_model = static_cast<int32_t>(e.sky_model);
  r.circumsolar_excluded = e.circumsolar_excluded;
  r.ground_albedo = e.ground_albedo;
  r.attenuation_turbidity = e.attenuation_turbidity;
  r.attenuation_turbidity_sigma = e.attenuation_turbidity_sigma;
  r.residual_rms = e.residual_rms;
  r.model_sigma = e.model_sigma;
  return r;
}

}  // namespace aerial::capi
