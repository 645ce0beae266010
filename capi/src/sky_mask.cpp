// C ABI: the occluder mask of whole-sky frames (shim over core/estimate/sky_mask).
#include "core/estimate/sky_mask.hpp"

#include <cstring>
#include <string>
#include <vector>

#include "capi/src/projection_convert.hpp"

namespace aerial::capi {
namespace {
aerial_sky_mask_options options_defaults() {
  aerial_sky_mask_options o;
  std::memset(&o, 0, sizeof o);
  o.struct_size = sizeof o;
  const SkyMaskOptions c;  // core's defaults are the ABI's
  o.dark_ratio = c.dark_ratio;
  o.foliage_ratio = c.foliage_ratio;
  o.blue_ratio = c.blue_ratio;
  o.min_sky_fraction = c.min_sky_fraction;
  o.margin_px = c.margin_px;
  o.min_elevation_rad = c.min_elevation_rad;
  for (int k = 0; k < 3; ++k) o.luminance_weights[k] = c.luminance_weights[k];
  return o;
}

// The largest series taken: a day of frames at one a minute is under 1,500.
constexpr std::int64_t kMaxSkyMaskFrames = 100000;
}  // namespace
}  // namespace aerial::capi

using namespace aerial;
using namespace aerial::capi;

extern "C" {

aerial_status aerial_sky_mask_options_defaults(aerial_sky_mask_options* options) {
  AERIAL_TRY
  check_not_null(options, "options");
  *options = options_defaults();
  AERIAL_CATCH
}

aerial_status aerial_sky_mask_compute(const aerial_image_view* frames, int64_t frame_count,
                                      const aerial_projection* projection,
                                      const aerial_sky_mask_options* options,
                                      aerial_image_view* mask) {
  AERIAL_TRY
  check_not_null(frames, "frames");
  if (frame_count < 1 || frame_count > kMaxSkyMaskFrames)
    fail(ErrorKind::InvalidArgument, "frame_count = ", frame_count, ": must be in [1, ",
         kMaxSkyMaskFrames, "]");
  aerial_sky_mask_options o = options_defaults();
  if (options) {
    check_struct(options, "options");
    o = read_struct(options, options_defaults());
  }
  std::vector<ImageView> views;
  views.reserve(static_cast<std::size_t>(frame_count));
  for (int64_t i = 0; i < frame_count; ++i) {
    const std::string name = "frames[" + std::to_string(i) + "]";
    views.push_back(to_core_image(&frames[i], name.c_str()));
  }
  const ImageView m = to_core_image(mask, "mask");
  const Projector projector(to_core_projection(projection, "projection"));
  SkyMaskOptions c;
  c.dark_ratio = o.dark_ratio;
  c.foliage_ratio = o.foliage_ratio;
  c.blue_ratio = o.blue_ratio;
  c.min_sky_fraction = o.min_sky_fraction;
  c.margin_px = o.margin_px;
  c.min_elevation_rad = o.min_elevation_rad;
  for (int k = 0; k < 3; ++k) c.luminance_weights[k] = o.luminance_weights[k];
  compute_sky_mask(views, projector, c, m);
  AERIAL_CATCH
}

}  // extern "C"
