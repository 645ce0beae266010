// C ABI: the turbidity tracker and video frame sources.
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <memory>
#include <new>

#include "capi/src/camera_profile_convert.hpp"
#include "capi/src/context.hpp"
#include "capi/src/estimate_convert.hpp"
#include "capi/src/projection_convert.hpp"
#include "core/common/validate.hpp"
#include "core/estimate/turbidity_tracker.hpp"
#include "core/io/video_reader.hpp"

struct aerial_tracker {
  aerial_tracker(const aerial::CameraResponse& r, const aerial::TrackerOptions& o) : impl(r, o) {}
  aerial::TurbidityTracker impl;
  std::shared_ptr<const aerial::CameraProfile> profile;  // options' camera_profile, copied
  mutable std::atomic<bool> in_use{false};               // one call at a time (AERIAL_ERROR_BUSY)
};

struct aerial_video {
  aerial_video(const std::string& source, std::int64_t max_pixels) : impl(source, max_pixels) {}
  aerial::VideoReader impl;
  mutable std::atomic<bool> in_use{false};
};

using namespace aerial;
using namespace aerial::capi;

namespace {

aerial_tracker_options tracker_defaults() {
  const TrackerOptions c;
  aerial_tracker_options o;
  std::memset(&o, 0, sizeof o);
  o.struct_size = sizeof o;
  o.process_noise_per_sqrt_s = c.process_noise_per_sqrt_s;
  o.measurement_sigma_min = c.measurement_sigma_min;
  o.sky_change_threshold = c.sky_change_threshold;
  o.probe_count = c.probe_count;
  o.sun_change_rad = c.sun_change_rad;
  o.max_skip_s = c.max_skip_s;
  o.lut_tolerance = c.lut_tolerance;
  o.lut_max_distance_m = c.lut_max_distance_m;
  o.observer_height_m = c.observer_height_m;
  o.scattering_model = static_cast<int32_t>(c.model);
  o.reset_sigma = c.reset_sigma;
  o.airlight_time_constant_s = c.airlight_time_constant_s;
  o.airlight_outlier_ratio = c.airlight_outlier_ratio;
  o.camera_profile = nullptr;
  return o;
}

TrackerOptions to_core_tracker_options(const aerial_tracker_options& o) {
  if (o.scattering_model < 0 || o.scattering_model > 2)
    fail(ErrorKind::InvalidArgument, "options->scattering_model = ", o.scattering_model,
         ": expected 0, 1 or 2");
  TrackerOptions c;
  c.process_noise_per_sqrt_s = o.process_noise_per_sqrt_s;
  c.measurement_sigma_min = o.measurement_sigma_min;
  c.sky_change_threshold = o.sky_change_threshold;
  c.probe_count = to_core_count(o.probe_count, "options->probe_count");
  c.sun_change_rad = o.sun_change_rad;
  c.max_skip_s = o.max_skip_s;
  c.lut_tolerance = o.lut_tolerance;
  c.lut_max_distance_m = o.lut_max_distance_m;
  c.observer_height_m = o.observer_height_m;
  c.model = static_cast<ScatteringModel>(o.scattering_model);
  c.reset_sigma = o.reset_sigma;
  c.airlight_time_constant_s = o.airlight_time_constant_s;
  c.airlight_outlier_ratio = o.airlight_outlier_ratio;
  validate_tracker_options(c);
  return c;
}

aerial_tracker_result tracker_result_defaults() {
  aerial_tracker_result r;
  std::memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  r.sky_model = static_cast<int32_t>(TurbidityEstimateOptions{}.sky_model);
  return r;
}

}  // namespace

extern "C" {

aerial_status aerial_tracker_options_defaults(aerial_tracker_options* options) {
  AERIAL_TRY
  check_not_null(options, "options");
  *options = tracker_defaults();
  AERIAL_CATCH
}

aerial_status aerial_tracker_create(const aerial_context* context,
                                    const aerial_tracker_options* options,
                                    aerial_tracker** tracker) {
  AERIAL_TRY
  check_not_null(tracker, "tracker");
  *tracker = nullptr;
  const ContextUse c(context, "context");
  aerial_tracker_options o = tracker_defaults();
  if (options) {
    check_struct(options, "options");
    o = read_struct(options, tracker_defaults());
  }
  *tracker = new aerial_tracker(c->response(), to_core_tracker_options(o));
  if (o.camera_profile) (*tracker)->profile = o.camera_profile->impl;
  AERIAL_CATCH
}

aerial_status aerial_tracker_destroy(aerial_tracker* tracker) {
  if (!tracker) return AERIAL_OK;
  try {  // not AERIAL_TRY: a destroy that succeeds leaves aerial_last_error() as it was
    claim_for_destroy(tracker->in_use, "tracker");
  } catch (...) {
    return handle_current_exception();
  }
  delete tracker;
  return AERIAL_OK;
}

aerial_status aerial_tracker_result_defaults(aerial_tracker_result* result) {
  AERIAL_TRY
  check_not_null(result, "result");
  *result = tracker_result_defaults();
  AERIAL_CATCH
}

aerial_status aerial_tracker_update(aerial_tracker* tracker, const aerial_image_view* frame,
                                    const aerial_projection* projection, aerial_direction sun,
                                    double time_s, const aerial_estimate_options* options,
                                    aerial_tracker_result* result,
                                    aerial_estimate_result* estimate) {
  AERIAL_TRY
  check_not_null(tracker, "tracker");
  const HandleUse use(tracker->in_use, "tracker");
  const ImageView f = to_core_image(frame, "frame");
  check_struct(result, "result");
  if (estimate) check_struct(estimate, "estimate", kEstimateResultFieldEnds[1]);
  const aerial_estimate_options o = read_estimate_options(options);
  const TurbidityEstimateOptions eo = to_core_estimate_options(o);
  ImageView mask;
  SkySamplerOptions so = to_core_sampler_options(o, &mask);
  if (!so.profile) so.profile = tracker->profile.get();
  const Projector projector(frame_projection(projection, so.profile, "projection"));
  const Direction s = to_core_sun(sun);
  require_finite(time_s, "time_s");
  const TrackerUpdate u = tracker->impl.update(f, projector, s, time_s, so, eo);
  aerial_tracker_result r = tracker_result_defaults();
  r.turbidity = u.turbidity;
  r.turbidity_sigma = u.turbidity_sigma;
  r.estimated = u.estimated ? 1 : 0;
  r.sky_changed = u.sky_changed ? 1 : 0;
  r.lut_rebuilt = u.lut_rebuilt ? 1 : 0;
  r.lut_turbidity = u.lut_turbidity;
  r.attenuation_turbidity = u.turbidity;
  r.attenuation_turbidity_sigma = u.turbidity_sigma;
  r.sky_model = static_cast<int32_t>(u.sky_model);
  r.airlight_valid = u.airlight_valid ? 1 : 0;
  for (int c = 0; c < 3; ++c) r.airlight_rgb[c] = u.airlight_rgb[c];
  r.measurement_held = u.measurement_held ? 1 : 0;
  r.filter_restarted = u.filter_restarted ? 1 : 0;
  write_struct(r, result);
  if (estimate)
    write_estimate_result(
        u.measurement
            ? to_public_result(u.measurement->estimate,
                               u.measurement->airlight_set ? &u.measurement->airlight_rgb : nullptr)
            : estimate_result_defaults(),
        estimate);
  AERIAL_CATCH
}

aerial_status aerial_tracker_atmosphere(const aerial_tracker* tracker,
                                        aerial_atmosphere* atmosphere) {
  AERIAL_TRY
  check_not_null(tracker, "tracker");
  const HandleUse use(tracker->in_use, "tracker");
  check_struct(atmosphere, "atmosphere");
  if (!tracker->impl.has_state())
    fail(ErrorKind::NoData, "tracker: no estimate yet (feed frames with aerial_tracker_update)");
  const Atmosphere a = tracker->impl.atmosphere();
  atmosphere->struct_size = sizeof(aerial_atmosphere);
  atmosphere->turbidity = a.turbidity;
  atmosphere->observer_height_m = a.observer_height_m;
  atmosphere->scattering_model = static_cast<int32_t>(a.model);
  AERIAL_CATCH
}

aerial_status aerial_video_open(const aerial_context* context, const char* source,
                                aerial_video** video) {
  AERIAL_TRY
  check_not_null(video, "video");
  *video = nullptr;
  check_not_null(source, "source");
  std::int64_t max_pixels = kDefaultMaxImagePixels;
  if (context) {
    const ContextUse c(context, "context");
    max_pixels = c->max_image_pixels();
  }
  *video = new aerial_video(source, max_pixels);
  AERIAL_CATCH
}

aerial_status aerial_video_destroy(aerial_video* video) {
  if (!video) return AERIAL_OK;
  try {  // not AERIAL_TRY: a destroy that succeeds leaves aerial_last_error() as it was
    claim_for_destroy(video->in_use, "video");
  } catch (...) {
    return handle_current_exception();
  }
  delete video;
  return AERIAL_OK;
}

aerial_status aerial_video_fps(const aerial_video* video, double* fps) {
  AERIAL_TRY
  check_not_null(video, "video");
  const HandleUse use(video->in_use, "video");
  check_not_null(fps, "fps");
  *fps = video->impl.fps();
  AERIAL_CATCH
}

aerial_status aerial_video_read(aerial_video* video, aerial_image** image, int32_t* has_frame) {
  AERIAL_TRY
  check_not_null(video, "video");
  const HandleUse use(video->in_use, "video");
  check_not_null(image, "image");
  check_not_null(has_frame, "has_frame");
  *image = nullptr;
  *has_frame = 0;
  OwnedImage o;
  if (!video->impl.read(&o)) return AERIAL_OK;
  *image = export_owned_image(std::move(o));
  *has_frame = 1;
  AERIAL_CATCH
}

}  // extern "C"
