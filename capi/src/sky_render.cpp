// C ABI: sky synthesis (Preetham or Hosek–Wilkie) into a sky frame (shim over core/sky/sky_render).
#include "core/sky/sky_render.hpp"

#include <cstring>

#include "capi/src/projection_convert.hpp"

namespace aerial::capi {
namespace {
aerial_sky_render_desc desc_defaults() {
  aerial_sky_render_desc d;
  std::memset(&d, 0, sizeof d);
  d.struct_size = sizeof d;
  const SkyRenderParams c;  // core's defaults are the ABI's
  d.turbidity = c.turbidity;
  d.sun.zenith_rad = c.sun.zenith_rad;
  d.sun.azimuth_rad = c.sun.azimuth_rad;
  d.exposure = c.exposure;
  d.projection = nullptr;  // the image's size, fisheye defaults
  d.sky_model = static_cast<int32_t>(c.sky_model);
  d.ground_albedo = c.ground_albedo;
  return d;
}
}  // namespace
}  // namespace aerial::capi

using namespace aerial;
using namespace aerial::capi;

extern "C" {

aerial_status aerial_sky_render_desc_defaults(aerial_sky_render_desc* desc) {
  AERIAL_TRY
  check_not_null(desc, "desc");
  *desc = desc_defaults();
  AERIAL_CATCH
}

aerial_status aerial_sky_render(const aerial_sky_render_desc* desc, aerial_image_view* image,
                                double* luminance_max) {
  AERIAL_TRY
  check_struct(desc, "desc");
  const aerial_sky_render_desc d = read_struct(desc, desc_defaults());
  const ImageView view = to_core_image(image, "image");
  Projection p;
  if (d.projection) {
    p = to_core_projection(d.projection, "desc->projection");
  } else {
    p.width = view.width;
    p.height = view.height;
  }
  SkyRenderParams params;
  params.turbidity = d.turbidity;
  params.sun = {d.sun.zenith_rad, d.sun.azimuth_rad};
  params.exposure = d.exposure;
  if (d.sky_model != AERIAL_SKY_MODEL_PREETHAM && d.sky_model != AERIAL_SKY_MODEL_HOSEK_WILKIE)
    fail(ErrorKind::InvalidArgument, "desc->sky_model = ", d.sky_model,
         ": expected AERIAL_SKY_MODEL_PREETHAM (0) or AERIAL_SKY_MODEL_HOSEK_WILKIE (1)");
  params.sky_model = static_cast<SkyModel>(d.sky_model);
  params.ground_albedo = d.ground_albedo;
  const double lmax = render_sky(params, p, view);
  if (luminance_max) *luminance_max = lmax;
  AERIAL_CATCH
}

}  // extern "C"
