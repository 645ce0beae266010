// C ABI: turbidity estimation (paper Sect. 3, Eq. 9) and airlight (shims over core/estimate).
#include <cstddef>
#include <cstring>
#include <vector>

#include "capi/src/estimate_convert.hpp"
#include "capi/src/projection_convert.hpp"
#include "core/estimate/airlight.hpp"
#include "core/estimate/frame_estimate.hpp"
#include "core/estimate/sample_estimate.hpp"
#include "core/estimate/turbidity_estimator.hpp"

namespace aerial::capi {
namespace {

const char* const kRobustModeNames[] = {"auto", "off", "ransac"};  // by value (aerial.h)
const char* const kTerminationNames[] = {"converged", "no-convergence", "failure"};
const char* const kResponseModeNames[] = {"auto", "held", "fit-exponent"};  // by value (aerial.h)

// The smallest struct_size accepted: up to and including turbidity (the first version's
// essentials); smaller sizes are INVALID_ARGUMENT.
constexpr std::size_t kResultMinSize = kEstimateResultFieldEnds[1];

// Fills the caller's result (whole fields inside its struct_size) and maps a failed fit to
// NOT_CONVERGED.
aerial_status write_result(const TurbidityEstimate& e, const std::array<double, 3>* airlight,
                           const std::string& structure_note, aerial_estimate_result* result) {
  write_estimate_result(to_public_result(e, airlight), result);
  if (e.termination == FitTermination::Failure)
    return set_error(AERIAL_ERROR_NOT_CONVERGED, "turbidity fit failed (" +
                                                     std::to_string(e.samples_used) +
                                                     " samples): the result is not usable");
  // AERIAL_ESTIMATE_NO_STRUCTURE: the status stays OK, aerial_last_error() says why.
  if (!structure_note.empty())
    return set_error(AERIAL_OK,
                     "turbidity estimate has no usable sky structure: " + structure_note);
  return AERIAL_OK;
}

}  // namespace
}  // namespace aerial::capi

using namespace aerial;
using namespace aerial::capi;

extern "C" {

const char* aerial_robust_mode_name(int32_t robust_mode) {
  return enum_name(kRobustModeNames, 3, robust_mode);
}

aerial_status aerial_robust_mode_from_name(const char* name, int32_t* robust_mode) {
  AERIAL_TRY
  enum_from_name(kRobustModeNames, 3, name, robust_mode, "robust_mode");
  AERIAL_CATCH
}

const char* aerial_response_mode_name(int32_t response_mode) {
  return enum_name(kResponseModeNames, 3, response_mode);
}

aerial_status aerial_response_mode_from_name(const char* name, int32_t* response_mode) {
  AERIAL_TRY
  enum_from_name(kResponseModeNames, 3, name, response_mode, "response_mode");
  AERIAL_CATCH
}

const char* aerial_termination_name(int32_t termination) {
  return enum_name(kTerminationNames, 3, termination);
}

aerial_status aerial_termination_from_name(const char* name, int32_t* termination) {
  AERIAL_TRY
  enum_from_name(kTerminationNames, 3, name, termination, "termination");
  AERIAL_CATCH
}

aerial_status aerial_estimate_options_defaults(aerial_estimate_options* options) {
  AERIAL_TRY
  check_not_null(options, "options");
  *options = estimate_options_defaults();
  AERIAL_CATCH
}

aerial_status aerial_estimate_result_defaults(aerial_estimate_result* result) {
  AERIAL_TRY
  check_not_null(result, "result");
  *result = estimate_result_defaults();
  AERIAL_CATCH
}

aerial_status aerial_turbidity_estimate(const aerial_image_view* sky,
                                        const aerial_projection* projection, aerial_direction sun,
                                        const aerial_estimate_options* options,
                                        aerial_estimate_result* result) {
  AERIAL_TRY
  const ImageView frame = to_core_image(sky, "sky");
  check_struct(result, "result", kResultMinSize);
  const aerial_estimate_options o = read_estimate_options(options);
  const TurbidityEstimateOptions co = to_core_estimate_options(o);
  const Direction s = to_core_sun(sun);
  ImageView mask;
  const SkySamplerOptions so = to_core_sampler_options(o, &mask);
  const Projector projector(frame_projection(projection, so.profile, "projection"));
  const FrameEstimate fe = estimate_turbidity_frame(frame, projector, s, so, co);
  return write_result(fe.estimate, fe.airlight_set ? &fe.airlight_rgb : nullptr, fe.structure_note,
                      result);
  AERIAL_CATCH
}

aerial_status aerial_turbidity_estimate_samples(const aerial_direction* directions,
                                                const double* luminance, int64_t count,
                                                aerial_direction sun,
                                                const aerial_estimate_options* options,
                                                aerial_estimate_result* result) {
  AERIAL_TRY
  check_struct(result, "result", kResultMinSize);
  const aerial_estimate_options o = read_estimate_options(options);
  const TurbidityEstimateOptions co = to_core_estimate_options(o);
  const Direction s = to_core_sun(sun);
  // aerial_direction → Direction; a count or pointer core refuses is passed on for its message.
  std::vector<Direction> views;
  if (directions != nullptr && count > 0 && count <= kMaxExplicitSamples) {
    views.resize(count);
    for (int64_t i = 0; i < count; ++i)
      views[i] = {directions[i].zenith_rad, directions[i].azimuth_rad};
  }
  const SampleEstimate e =
      estimate_turbidity_samples(views.empty() ? nullptr : views.data(), luminance, count, s, co);
  return write_result(e.estimate, nullptr, e.structure_note, result);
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

aerial_status aerial_airlight_ring_estimate(const aerial_image_view* sky,
                                            const aerial_projection* projection, double band_rad,
                                            double percentile, int64_t ring_count,
                                            float* ring_rgb) {
  AERIAL_TRY
  const ImageView frame = to_core_image(sky, "sky");
  check_not_null(ring_rgb, "ring_rgb");
  if (ring_count < 1 || ring_count > 4096)
    fail(ErrorKind::InvalidArgument, "ring_count = ", ring_count, ": must be in [1, 4096]");
  const Projector projector(to_core_projection(projection, "projection"));
  const std::vector<double> ring =
      estimate_airlight_ring(frame, projector, band_rad, percentile, static_cast<int>(ring_count));
  for (std::size_t i = 0; i < ring.size(); ++i) ring_rgb[i] = static_cast<float>(ring[i]);
  AERIAL_CATCH
}

}  // extern "C"
