#include "capi/src/estimate_convert.hpp"

#include <cstddef>
#include <cstring>

#include "capi/src/camera_profile_convert.hpp"
#include "core/common/validate.hpp"
#include "core/estimate/estimate_quality.hpp"
#include "core/sky/preetham.hpp"
#include "core/sky/sky_model.hpp"

namespace aerial::capi {

static_assert(AERIAL_SKY_MODEL_PREETHAM == static_cast<int>(SkyModel::Preetham));
static_assert(AERIAL_SKY_MODEL_HOSEK_WILKIE == static_cast<int>(SkyModel::HosekWilkie));
// The ABI has one seed, for the sampler and the fit: their defaults must agree.
static_assert(SkySamplerOptions{}.seed == TurbidityEstimateOptions{}.seed);
// The domain bounds, the default albedo and the AERIAL_ESTIMATE_* flags need no assert: core
// defines them from core/common/constants.h.
static_assert(AERIAL_TERMINATION_CONVERGED == static_cast<int>(FitTermination::Converged));
static_assert(AERIAL_TERMINATION_NO_CONVERGENCE == static_cast<int>(FitTermination::NoConvergence));
static_assert(AERIAL_TERMINATION_FAILURE == static_cast<int>(FitTermination::Failure));
static_assert(AERIAL_ROBUST_MODE_AUTO == static_cast<int>(RobustMode::Auto));
static_assert(AERIAL_ROBUST_MODE_OFF == static_cast<int>(RobustMode::Off));
static_assert(AERIAL_ROBUST_MODE_RANSAC == static_cast<int>(RobustMode::Ransac));
static_assert(AERIAL_RESPONSE_MODE_AUTO == static_cast<int>(ResponseMode::Auto));
static_assert(AERIAL_RESPONSE_MODE_HELD == static_cast<int>(ResponseMode::Held));
static_assert(AERIAL_RESPONSE_MODE_FIT_EXPONENT == static_cast<int>(ResponseMode::FitExponent));

aerial_estimate_options estimate_options_defaults() {
  aerial_estimate_options o;
  std::memset(&o, 0, sizeof o);
  o.struct_size = sizeof o;
  // core's defaults are the ABI's: the sampler's and the estimator's option structs
  const SkySamplerOptions sampler;
  o.sample_count = sampler.sample_count;
  o.min_elevation_rad = sampler.min_elevation_rad;
  o.sun_exclusion_rad = sampler.sun_exclusion_rad;
  o.saturation_level = sampler.saturation_level;
  o.dark_level = sampler.dark_level;
  for (int i = 0; i < 3; ++i) o.luminance_weights[i] = sampler.luminance_weights[i];
  o.sky_mask = nullptr;  // sampler.mask: no mask
  const TurbidityEstimateOptions core;
  o.seed = core.seed;  // the sampler and the fit share the ABI's one seed
  o.robust_mode = static_cast<int32_t>(core.robust_mode);
  o.ransac_iterations = core.ransac_iterations;
  o.ransac_threshold = core.ransac_threshold;
  o.refine_sun = !core.refine_sun         ? AERIAL_REFINE_SUN_OFF
                 : core.refine_sun_zenith ? AERIAL_REFINE_SUN_FULL
                                          : AERIAL_REFINE_SUN_AZIMUTH;
  o.turbidity_min = core.turbidity_min;  // 0: the sky model's bounds
  o.turbidity_max = core.turbidity_max;
  o.sky_model = static_cast<int32_t>(core.sky_model);
  o.ground_albedo = core.ground_albedo;
  o.sun_search_rad = core.sun_search_rad;
  o.circumsolar_rad = core.circumsolar_rad;
  o.poor_fit_residual_rms = core.poor_fit_residual_rms;
  o.poor_fit_inlier_fraction = core.poor_fit_inlier_fraction;
  o.poor_fit_sun_moved_rad = core.poor_fit_sun_moved_rad;
  o.response_mode = static_cast<int32_t>(core.response_mode);
  o.response_exponent = core.response_exponent;
  o.camera_profile = nullptr;  // sampler.profile: none
  return o;
}

aerial_estimate_result estimate_result_defaults() {
  aerial_estimate_result r;
  std::memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  r.termination = static_cast<int32_t>(TurbidityEstimate{}.termination);  // Failure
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
         ": expected AERIAL_ROBUST_MODE_AUTO (0), _OFF (1) or _RANSAC (2)");
  TurbidityEstimateOptions c;
  c.robust_mode = static_cast<RobustMode>(o.robust_mode);
  c.ransac_iterations = to_core_count(o.ransac_iterations, "options->ransac_iterations");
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
  if (o.response_mode < AERIAL_RESPONSE_MODE_AUTO ||
      o.response_mode > AERIAL_RESPONSE_MODE_FIT_EXPONENT)
    fail(ErrorKind::InvalidArgument, "options->response_mode = ", o.response_mode,
         ": expected AERIAL_RESPONSE_MODE_AUTO (0), _HELD (1) or _FIT_EXPONENT (2)");
  c.response_mode = static_cast<ResponseMode>(o.response_mode);
  c.response_exponent = o.response_exponent;
  validate_estimate_options(c);
  return c;
}

SkySamplerOptions to_core_sampler_options(const aerial_estimate_options& o,
                                          ImageView* mask_storage) {
  SkySamplerOptions so;
  so.sample_count = to_core_count(o.sample_count, "options->sample_count");
  so.seed = o.seed;
  so.min_elevation_rad = o.min_elevation_rad;
  so.sun_exclusion_rad = o.sun_exclusion_rad;
  so.saturation_level = o.saturation_level;
  so.dark_level = o.dark_level;
  for (int c = 0; c < 3; ++c) so.luminance_weights[c] = o.luminance_weights[c];
  if (o.sky_mask) {
    *mask_storage = to_core_image(o.sky_mask, "options->sky_mask");
    so.mask = mask_storage;
  }
  so.profile = core_profile(o.camera_profile);
  return so;
}

Projection frame_projection(const aerial_projection* projection, const CameraProfile* profile,
                            const char* name) {
  if (projection == nullptr && profile != nullptr && profile->has_geometry)
    return profile->geometry;
  if (projection == nullptr)
    fail(ErrorKind::InvalidArgument, name,
         " is NULL (and no camera profile with a geometry is given)");
  return to_core_projection(projection, name);
}

Direction to_core_sun(aerial_direction sun) {
  require_finite(sun.zenith_rad, "sun.zenith_rad");
  require_finite(sun.azimuth_rad, "sun.azimuth_rad");
  const Direction d{sun.zenith_rad, sun.azimuth_rad};
  check_above_horizon(d, "sun");
  return d;
}

void write_estimate_result(const aerial_estimate_result& r, aerial_estimate_result* out) {
  const uint32_t size = out->struct_size;
  std::size_t n = 0;
  for (std::size_t end : kEstimateResultFieldEnds)
    if (end <= size) n = end;
  std::memcpy(out, &r, n);
  out->struct_size = size;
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
  r.response_exponent = e.response_exponent;
  r.response_exponent_sigma = e.response_exponent_sigma;
  r.turbidity_response_correlation = e.turbidity_response_correlation;
  r.turbidity_sigma_fit = e.turbidity_sigma_fit;
  r.turbidity_sigma_sky = e.turbidity_sigma_sky;
  r.sun_mismatch_cost_ratio = e.sun_mismatch_cost_ratio;
  return r;
}

}  // namespace aerial::capi
