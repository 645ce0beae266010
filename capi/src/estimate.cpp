// C ABI: turbidity estimation (paper Sect. 3, Eq. 9) and airlight (shims over core/estimate).
#include <cmath>
#include <cstring>
#include <vector>

#include "capi/src/projection_convert.hpp"
#include "core/common/validate.hpp"
#include "core/estimate/airlight.hpp"
#include "core/estimate/frame_estimate.hpp"
#include "core/estimate/turbidity_estimator.hpp"
#include "core/sky/preetham.hpp"

namespace aerial::capi {
namespace {

constexpr double kDeg = M_PI / 180.0;

aerial_estimate_options options_defaults() {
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
  o.turbidity_min = AERIAL_SKY_TURBIDITY_MIN;
  o.turbidity_max = AERIAL_SKY_TURBIDITY_MAX;
  o.luminance_weights[0] = 0.2126;
  o.luminance_weights[1] = 0.7152;
  o.luminance_weights[2] = 0.0722;
  o.sky_mask = nullptr;
  return o;
}

aerial_estimate_result result_defaults() {
  aerial_estimate_result r;
  std::memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  r.termination = AERIAL_TERMINATION_FAILURE;
  return r;
}

aerial_estimate_options read_options(const aerial_estimate_options* options) {
  if (options == nullptr) return options_defaults();
  check_struct(options, "options");
  return read_struct(options, options_defaults());
}

TurbidityEstimateOptions to_core_options(const aerial_estimate_options& o) {
  if (o.robust_mode < 0 || o.robust_mode > 2)
    fail(ErrorKind::InvalidArgument, "options->robust_mode = ", o.robust_mode,
         ": expected AERIAL_ROBUST_AUTO (0), _OFF (1) or _RANSAC (2)");
  TurbidityEstimateOptions c;
  c.robust_mode = static_cast<RobustMode>(o.robust_mode);
  c.ransac_iterations = o.ransac_iterations;
  c.ransac_threshold = o.ransac_threshold;
  c.refine_sun = o.refine_sun != 0;
  c.turbidity_min = o.turbidity_min;
  c.turbidity_max = o.turbidity_max;
  c.seed = o.seed;
  validate_estimate_options(c);
  return c;
}

Direction to_core_sun(aerial_direction sun) {
  require_finite(sun.zenith_rad, "sun.zenith_rad");
  require_finite(sun.azimuth_rad, "sun.azimuth_rad");
  const Direction d{sun.zenith_rad, sun.azimuth_rad};
  check_above_horizon(d, "sun");
  return d;
}

// Fills the caller's result (of its struct_size) and maps a failed fit to NOT_CONVERGED.
aerial_status write_result(const TurbidityEstimate& e, const std::array<double, 3>* airlight,
                           aerial_estimate_result* result) {
  aerial_estimate_result r = result_defaults();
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
  const uint32_t size = result->struct_size;
  std::memcpy(result, &r, size < sizeof r ? size : sizeof r);
  result->struct_size = size;
  if (e.termination == FitTermination::Failure)
    return set_error(AERIAL_ERROR_NOT_CONVERGED, "turbidity fit failed (" +
                                                     std::to_string(e.samples_used) +
                                                     " samples): the result is not usable");
  return AERIAL_OK;
}

}  // namespace
}  // namespace aerial::capi

using namespace aerial;
using namespace aerial::capi;

extern "C" {

aerial_status aerial_estimate_options_defaults(aerial_estimate_options* options) {
  AERIAL_TRY
  check_not_null(options, "options");
  *options = options_defaults();
  AERIAL_CATCH
}

aerial_status aerial_estimate_result_defaults(aerial_estimate_result* result) {
  AERIAL_TRY
  check_not_null(result, "result");
  *result = result_defaults();
  AERIAL_CATCH
}

aerial_status aerial_estimate_turbidity(const aerial_image_view* sky,
                                        const aerial_projection* projection, aerial_direction sun,
                                        const aerial_estimate_options* options,
                                        aerial_estimate_result* result) {
  AERIAL_TRY
  const ImageView frame = to_core_image(sky, "sky");
  check_struct(result, "result", sizeof(uint32_t) + sizeof(double));
  const Projector projector(to_core_projection(projection, "projection"));
  const aerial_estimate_options o = read_options(options);
  const TurbidityEstimateOptions co = to_core_options(o);
  const Direction s = to_core_sun(sun);
  ImageView mask;
  SkySamplerOptions so;
  so.sample_count = o.sample_count;
  so.seed = o.seed;
  so.min_elevation_rad = o.min_elevation_rad;
  so.sun_exclusion_rad = o.sun_exclusion_rad;
  so.saturation_level = o.saturation_level;
  so.dark_level = o.dark_level;
  for (int c = 0; c < 3; ++c) so.luminance_weights[c] = o.luminance_weights[c];
  if (o.sky_mask) {
    mask = to_core_image(o.sky_mask, "options->sky_mask");
    so.mask = &mask;
  }
  const FrameEstimate fe = estimate_turbidity_frame(frame, projector, s, so, co);
  return write_result(fe.estimate, fe.airlight_set ? &fe.airlight_rgb : nullptr, result);
  AERIAL_CATCH
}

aerial_status aerial_estimate_turbidity_samples(const aerial_direction* directions,
                                                const double* luminance, int32_t count,
                                                aerial_direction sun,
                                                const aerial_estimate_options* options,
                                                aerial_estimate_result* result) {
  AERIAL_TRY
  check_struct(result, "result", sizeof(uint32_t) + sizeof(double));
  if (count < 0 || count > 10000000)
    fail(ErrorKind::InvalidArgument, "count = ", count, ": must be in [0, 10000000]");
  if (count < 3) fail(ErrorKind::NoData, "count = ", count, ": at least 3 samples are needed");
  check_not_null(directions, "directions");
  check_not_null(luminance, "luminance");
  const aerial_estimate_options o = read_options(options);
  const TurbidityEstimateOptions co = to_core_options(o);
  const Direction s = to_core_sun(sun);
  std::vector<glm::dvec3> views(count);
  std::vector<double> lum(luminance, luminance + count);
  for (int32_t i = 0; i < count; ++i) {
    if (!std::isfinite(directions[i].zenith_rad) || !std::isfinite(directions[i].azimuth_rad))
      fail(ErrorKind::InvalidArgument, "directions[", i, "]: zenith and azimuth must be finite");
    if (directions[i].zenith_rad < 0 || directions[i].zenith_rad >= M_PI / 2)
      fail(ErrorKind::OutOfDomain, "directions[", i, "].zenith_rad = ", directions[i].zenith_rad,
           ": must be in [0, pi/2) (above the horizon)");
    views[i] = to_vector({directions[i].zenith_rad, directions[i].azimuth_rad});
  }
  const TurbidityEstimate e = estimate_turbidity(views, lum, s, co);
  return write_result(e, nullptr, result);
  AERIAL_CATCH
}

aerial_status aerial_airlight_estimate(const aerial_image_view* sky,
                                       const aerial_projection* projection, double band_rad,
                                       double percentile, double airlight_rgb[3]) {
  AERIAL_TRY
  const ImageView frame = to_core_image(sky, "sky");
  check_not_null(airlight_rgb, "airlight_rgb");
  const Projector projector(to_core_projection(projection, "projection"));
  const auto a = estimate_airlight(frame, projector, band_rad, percentile);
  for (int c = 0; c < 3; ++c) airlight_rgb[c] = a[c];
  AERIAL_CATCH
}

}  // extern "C"
