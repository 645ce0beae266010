/* CPU rendering through the C ABI from C99: apply, remove round trip, in place, bad input. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "aerial/aerial.h"

static int failures = 0;
#define CHECK(cond)                                                               \
  do {                                                                            \
    if (!(cond)) {                                                                \
      fprintf(stderr, "%s:%d: CHECK(%s) failed: %s\n", __FILE__, __LINE__, #cond, \
              aerial_last_error());                                               \
      ++failures;                                                                 \
    }                                                                             \
  } while (0)

int main(void) {
  enum { W = 13, H = 5 };
  float src[H][W][3], hazy[H][W][3], back[H][W][3], depth[H][W];
  aerial_context* ctx = NULL;
  aerial_atmosphere atm;
  aerial_render_options opt;
  aerial_render_report rep;
  aerial_image_view s, d, h, b;
  int x, y, c;
  for (y = 0; y < H; ++y)
    for (x = 0; x < W; ++x) {
      for (c = 0; c < 3; ++c) src[y][x][c] = 0.1f * (float)c + 0.02f * (float)x;
      depth[y][x] = x == 0 ? 0.0f : 150.0f * (float)x; /* column 0: no geometry */
    }
  CHECK(aerial_context_create(NULL, &ctx) == AERIAL_OK);
  CHECK(aerial_atmosphere_defaults(&atm) == AERIAL_OK);
  atm.turbidity = 3.0;
  CHECK(aerial_render_options_defaults(&opt) == AERIAL_OK);
  CHECK(aerial_render_report_defaults(&rep) == AERIAL_OK);
  opt.airlight_rgb[0] = 0.9, opt.airlight_rgb[1] = 0.9, opt.airlight_rgb[2] = 0.95;
  s.data = src, s.width = W, s.height = H, s.stride_bytes = W * 12,
  s.format = AERIAL_PIXEL_FORMAT_RGB32F;
  s.transfer = AERIAL_TRANSFER_FUNCTION_LINEAR;
  h = s, h.data = hazy;
  b = s, b.data = back;
  d = s, d.data = depth, d.stride_bytes = W * 4, d.format = AERIAL_PIXEL_FORMAT_R32F;

  CHECK(aerial_render_apply(ctx, &atm, &s, &d, &h, &opt, &rep) == AERIAL_OK);
  CHECK(rep.pixels_processed == (W - 1) * H);
  CHECK(rep.pixels_skipped == H);
  CHECK(aerial_render_remove(ctx, &atm, &h, &d, &b, &opt, &rep) == AERIAL_OK);
  for (y = 0; y < H; ++y)
    for (x = 0; x < W; ++x)
      for (c = 0; c < 3; ++c) {
        CHECK(fabsf(back[y][x][c] - src[y][x][c]) < 1e-5f); /* float rounding through 1/Γ */
        if (x == 0) CHECK(memcmp(&hazy[y][x][c], &src[y][x][c], sizeof(float)) == 0);
        if (x > 0) CHECK(hazy[y][x][c] != src[y][x][c]);
      }
  CHECK(aerial_render_apply(ctx, &atm, &h, &d, &h, NULL, NULL) ==
        AERIAL_OK); /* in place, defaults */

  depth[2][7] = -1.0f;
  CHECK(aerial_render_apply(ctx, &atm, &s, &d, &h, &opt, &rep) == AERIAL_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(aerial_last_error(), "depth(7, 2)") != NULL);
  depth[2][7] = 100.0f;
  d.width = W - 1;
  CHECK(aerial_render_apply(ctx, &atm, &s, &d, &h, &opt, &rep) == AERIAL_ERROR_INVALID_ARGUMENT);
  CHECK(aerial_render_apply(ctx, &atm, &s, NULL, &h, &opt, &rep) == AERIAL_ERROR_INVALID_ARGUMENT);
  CHECK(aerial_render_apply(NULL, &atm, &s, &d, &h, &opt, &rep) == AERIAL_ERROR_INVALID_ARGUMENT);
  aerial_context_destroy(ctx);
  if (failures) fprintf(stderr, "%d failure(s)\n", failures);
  return failures ? 1 : 0;
}
