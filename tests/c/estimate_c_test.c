/* C99 use of the estimation ABI: render a sky, estimate it back, check a bad input's status. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "aerial/aerial.h"

#define CHECK(cond, ...)                               \
  do {                                                 \
    if (!(cond)) {                                     \
      fprintf(stderr, "%s:%d: ", __FILE__, __LINE__);  \
      fprintf(stderr, __VA_ARGS__);                    \
      fprintf(stderr, " (%s)\n", aerial_last_error()); \
      return 1;                                        \
    }                                                  \
  } while (0)

int main(void) {
  const double deg = 3.14159265358979323846 / 180.0;
  aerial_image* owner = NULL;
  aerial_image_view img;
  aerial_projection proj;
  aerial_sky_render_desc desc;
  aerial_estimate_options opt;
  aerial_estimate_result res;
  aerial_direction sun;
  aerial_status s;
  sun.zenith_rad = 30 * deg;
  sun.azimuth_rad = 200 * deg;
  CHECK(aerial_image_create(320, 240, AERIAL_PIXEL_FORMAT_RGBA32F, AERIAL_TRANSFER_FUNCTION_LINEAR,
                            &owner) == AERIAL_OK,
        "create");
  CHECK(aerial_image_borrow(owner, &img) == AERIAL_OK, "borrow");
  aerial_projection_defaults(&proj);
  proj.kind = AERIAL_PROJECTION_KIND_FISHEYE_EQUISOLID;
  proj.width = 320;
  proj.height = 240;
  aerial_sky_render_desc_defaults(&desc);
  desc.turbidity = 3.5;
  desc.sun = sun;
  desc.exposure = 0.02;
  desc.projection = &proj;
  CHECK(aerial_sky_render(&desc, &img, NULL) == AERIAL_OK, "render");
  aerial_estimate_options_defaults(&opt);
  aerial_estimate_result_defaults(&res);
  CHECK(aerial_turbidity_estimate(&img, &proj, sun, &opt, &res) == AERIAL_OK, "estimate");
  /* Float frame: only float32 rounding of the pixels remains, ~1e-5 in T. */
  CHECK(fabs(res.turbidity - 3.5) < 1e-3, "T = %g, expected 3.5", res.turbidity);
  CHECK(res.termination == AERIAL_TERMINATION_CONVERGED, "termination %d", (int)res.termination);
  sun.zenith_rad = 95 * deg;
  s = aerial_turbidity_estimate(&img, &proj, sun, &opt, &res);
  CHECK(s == AERIAL_ERROR_OUT_OF_DOMAIN, "sun below the horizon gave %s", aerial_status_name(s));
  CHECK(aerial_image_destroy(owner) == AERIAL_OK, "destroy");
  CHECK(aerial_image_destroy(NULL) == AERIAL_OK, "destroy NULL");
  return 0;
}
