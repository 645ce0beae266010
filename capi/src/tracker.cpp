// C ABI: the turbidity tracker and video frame sources.
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <new>

#include "capi/src/context.hpp"
#include "capi/src/estimate_convert.hpp"
#include "capi/src/projection_convert.hpp"
#include "core/common/validate.hpp"
#include "core/estimate/turbidity_tracker.hpp"
#include "core/io/video_reader.hpp"

struct aerial_tracker {
  aerial_tracker(const aerial::CameraResponse& r, const aerial::TrackerOptions& o) : impl(r, o) {}
  aerial::TurbidityTracker impl;
};

struct aerial_video {
  aerial_video(const std::string& source, std::int64_t max_pixels) : impl(source, max_pixels) {}
  aerial::VideoReader impl;
};

using namespace aerial;
using namespace aerial::capi;

namespace {

static_assert(AERIAL_MODEL_MORALES2014 == static_cast<int>(ScatteringModel::Morales2014));
static_assert(AERIAL_MODEL_ZHAO == static_cast<int>(ScatteringModel::Zhao));
static_assert(AERIAL_MODEL_PREETHAM1999 == static_cast<int>(ScatteringModel::Preetham1999));

#define AERIAL_OPTIONS_END(f) \
  (offsetof(aerial_tracker_options, f) + sizeof(aerial_tracker_options::f))
#define AERIAL_RESULT_END(f) (offsetof(aerial_tracker_result, f) + sizeof(aerial_tracker_result::f))
// Tracker options: the first version ends at reset_sigma; then the fields appended since, in order.
constexpr std::size_t kOptionsV1 = AERIAL_OPTIONS_END(reset_sigma);
constexpr std::size_t kOptionsTimeConstantEnd = AERIAL_OPTIONS_END(airlight_time_constant_s);
constexpr std::size_t kOptionsOutlierRatioEnd = AERIAL_OPTIONS_END(airlight_outlier_ratio);
static_assert(kOptionsOutlierRatioEnd == sizeof(aerial_tracker_options),
              "the tracker options' field ends must end with its last field");
// Tracker result: the first version ends at `estimate` (the header's first "appended" mark).
// Where its whole fields end from there, in order: atmosphere is one unit, and airlight_valid is
// written only with airlight_rgb (a flag must not claim a value the caller did not get).
constexpr std::size_t kResultV1 = AERIAL_RESULT_END(estimate);
constexpr std::size_t kResultFieldEnds[] = {kResultV1,
                                            AERIAL_RESULT_END(attenuation_turbidity),
                                            AERIAL_RESULT_END(attenuation_turbidity_sigma),
                                            AERIAL_RESULT_END(atmosphere),
                                            AERIAL_RESULT_END(sky_model),
                                            AERIAL_RESULT_END(airlight_rgb)};
static_assert(std::end(kResultFieldEnds)[-1] == sizeof(aerial_tracker_result),
              "kResultFieldEnds must end with aerial_tracker_result's last field");
static_assert(offsetof(aerial_tracker_result, airlight_valid) <
              offsetof(aerial_tracker_result, airlight_rgb));
#undef AERIAL_OPTIONS_END
#undef AERIAL_RESULT_END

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
  o.model = static_cast<int32_t>(c.model);
  o.reset_sigma = c.reset_sigma;
  o.airlight_time_constant_s = c.airlight_time_constant_s;
  o.airlight_outlier_ratio = c.airlight_outlier_ratio;
  return o;
}

TrackerOptions to_core_tracker_options(const aerial_tracker_options& o) {
  if (o.model < 0 || o.model > 2)
    fail(ErrorKind::InvalidArgument, "options->model = ", o.model, ": expected 0, 1 or 2");
  TrackerOptions c;
  c.process_noise_per_sqrt_s = o.process_noise_per_sqrt_s;
  c.measurement_sigma_min = o.measurement_sigma_min;
  c.sky_change_threshold = o.sky_change_threshold;
  c.probe_count = o.probe_count;
  c.sun_change_rad = o.sun_change_rad;
  c.max_skip_s = o.max_skip_s;
  c.lut_tolerance = o.lut_tolerance;
  c.lut_max_distance_m = o.lut_max_distance_m;
  c.observer_height_m = o.observer_height_m;
  c.model = static_cast<ScatteringModel>(o.model);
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
  r.estimate = estimate_result_defaults();
  r.atmosphere.struct_size = sizeof r.atmosphere;
  const Atmosphere a;  // what a tracker with default options reports
  r.atmosphere.turbidity = a.turbidity;
  r.atmosphere.observer_height_m = a.observer_height_m;
  r.atmosphere.model = static_cast<int32_t>(a.model);
  r.sky_model = static_cast<int32_t>(TurbidityEstimateOptions{}.sky_model);
  return r;
}

aerial_atmosphere to_public_atmosphere(const Atmosphere& a) {
  aerial_atmosphere out;
  std::memset(&out, 0, sizeof out);
  out.struct_size = sizeof out;
  out.turbidity = a.turbidity;
  out.observer_height_m = a.observer_height_m;
  out.model = static_cast<int32_t>(a.model);
  return out;
}

// Whole fields of r inside the caller's struct_size (at least kResultV1), nothing past it.
void write_tracker_result(const aerial_tracker_result& r, aerial_tracker_result* out) {
  const uint32_t size = out->struct_size;
  std::size_t n = 0;
  for (std::size_t end : kResultFieldEnds)
    if (end <= size) n = end;
  std::memcpy(out, &r, n);
  out->struct_size = size;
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
  const Context& c = to_core_context(context, "context");
  aerial_tracker_options o = tracker_defaults();
  if (options) {
    check_struct(options, "options", kOptionsV1);
    o = read_struct(options, tracker_defaults(),
                    {kOptionsV1, kOptionsTimeConstantEnd, kOptionsOutlierRatioEnd});
  }
  *tracker = new aerial_tracker(c.response(), to_core_tracker_options(o));
  AERIAL_CATCH
}

aerial_status aerial_tracker_destroy(aerial_tracker* tracker) {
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
                                    aerial_tracker_result* result) {
  AERIAL_TRY
  check_not_null(tracker, "tracker");
  const ImageView f = to_core_image(frame, "frame");
  check_struct(result, "result", kResultV1);
  const Projector projector(to_core_projection(projection, "projection"));
  const aerial_estimate_options o = read_estimate_options(options);
  const TurbidityEstimateOptions eo = to_core_estimate_options(o);
  ImageView mask;
  const SkySamplerOptions so = to_core_sampler_options(o, &mask);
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
  if (u.measurement)
    r.estimate =
        to_public_result(u.measurement->estimate,
                         u.measurement->airlight_set ? &u.measurement->airlight_rgb : nullptr);
  r.atmosphere = to_public_atmosphere(u.atmosphere);
  r.sky_model = static_cast<int32_t>(u.sky_model);
  r.airlight_valid = u.airlight_valid ? 1 : 0;
  for (int c = 0; c < 3; ++c) r.airlight_rgb[c] = u.airlight_rgb[c];
  write_tracker_result(r, result);
  AERIAL_CATCH
}

aerial_status aerial_video_open(const char* source, aerial_video** video) {
  AERIAL_TRY
  check_not_null(video, "video");
  *video = nullptr;
  check_not_null(source, "source");
  *video = new aerial_video(source, max_image_pixels());
  AERIAL_CATCH
}

aerial_status aerial_context_video_open(const aerial_context* context, const char* source,
                                        aerial_video** video) {
  AERIAL_TRY
  check_not_null(video, "video");
  *video = nullptr;
  const Context& c = to_core_context(context, "context");
  check_not_null(source, "source");
  *video = new aerial_video(source, c.max_image_pixels());
  AERIAL_CATCH
}

aerial_status aerial_video_close(aerial_video* video) {
  delete video;
  return AERIAL_OK;
}

aerial_status aerial_video_fps(const aerial_video* video, double* fps) {
  AERIAL_TRY
  check_not_null(video, "video");
  check_not_null(fps, "fps");
  *fps = video->impl.fps();
  AERIAL_CATCH
}

aerial_status aerial_video_read(aerial_video* video, aerial_image_view* image, int32_t* has_frame) {
  AERIAL_TRY
  check_not_null(video, "video");
  check_not_null(image, "image");
  check_not_null(has_frame, "has_frame");
  *has_frame = 0;
  OwnedImage o;
  if (!video->impl.read(&o)) return AERIAL_OK;
  export_owned_image(std::move(o), image);
  *has_frame = 1;
  AERIAL_CATCH
}

}  // extern "C"
