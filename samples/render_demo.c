/* Aerial perspective on a built-in scene (issue 4): a row of coloured blocks from 500 m to 60 km
 * standing on terrain that recedes to the horizon, under a sky with no geometry. Writes the scene
 * before haze, with the haze of T = 1.9 and T = 4.36 (Eq. 16), the T = 1.9 image re-rendered as
 * T = 4.36 (Eq. 18), and the haze removed again (inverse Eq. 16), as PNGs into DIR.
 * Usage: sample_render_demo [DIR=.]   (C99, aerial.h only) */
#include <stdio.h>
#include <string.h>

#include "aerial/aerial.h"

#define W 960
#define H 360

static int check(aerial_status s, const char* what) {
  if (s == AERIAL_OK) return 0;
  fprintf(stderr, "render_demo: %s: %s: %s\n", what, aerial_status_name(s), aerial_last_error());
  return 1;
}

static int save(const char* dir, const char* name, const aerial_image_view* image) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  if (check(aerial_image_save(path, image, NULL), path)) return 1;
  printf("wrote %s\n", path);
  return 0;
}

int main(int argc, char** argv) {
  static const double distances_m[8] = {500, 1000, 2000, 5000, 10000, 20000, 40000, 60000};
  static const unsigned char colours[4][3] = {
      {200, 60, 40}, {60, 150, 70}, {50, 80, 190}, {230, 200, 90}};
  const char* dir = argc > 1 ? argv[1] : ".";
  aerial_context* ctx = NULL;
  aerial_atmosphere clear, hazy;
  aerial_render_options opt;
  aerial_render_report rep;
  aerial_image_view scene, depth, out, back;
  int x, y, k, rc = 1;
  memset(&scene, 0, sizeof scene);
  memset(&depth, 0, sizeof depth);
  memset(&out, 0, sizeof out);
  memset(&back, 0, sizeof back);
  if (check(aerial_context_create(NULL, &ctx), "context")) return 1;
  if (check(aerial_image_allocate(W, H, AERIAL_PIXEL_RGB8, AERIAL_TRANSFER_SRGB, &scene),
            "scene") ||
      check(aerial_image_allocate(W, H, AERIAL_PIXEL_R32F, AERIAL_TRANSFER_LINEAR, &depth),
            "depth") ||
      check(aerial_image_allocate(W, H, AERIAL_PIXEL_RGB8, AERIAL_TRANSFER_SRGB, &out), "out") ||
      check(aerial_image_allocate(W, H, AERIAL_PIXEL_RGB8, AERIAL_TRANSFER_SRGB, &back), "back"))
    goto done;

  /* Sky above the horizon (row H/2): blue gradient, depth +inf = no geometry. Terrain below: a
   * ground plane seen from 2 m, s = 2 m · f / (row − horizon) with f = 4000 px, clipped to 60 km.
   */
  for (y = 0; y < H; ++y) {
    unsigned char* px = (unsigned char*)scene.data + scene.stride_bytes * y;
    float* d = (float*)((unsigned char*)depth.data + depth.stride_bytes * y);
    for (x = 0; x < W; ++x) {
      if (y < H / 2) {
        px[3 * x] = (unsigned char)(90 + y / 3), px[3 * x + 1] = (unsigned char)(140 + y / 4);
        px[3 * x + 2] = 230;
        d[x] = 1.0f / 0.0f;
      } else {
        double s = 2.0 * 4000.0 / (double)(y - H / 2 + 1);
        int stripe = ((int)(s / 250.0) + x / 40) % 2;
        px[3 * x] = (unsigned char)(70 + 20 * stripe),
               px[3 * x + 1] = (unsigned char)(100 + 25 * stripe);
        px[3 * x + 2] = 50;
        d[x] = (float)(s < 60000.0 ? s : 60000.0);
      }
    }
  }
  /* Eight blocks, 100 px wide, standing on the horizon line; nearer ones are taller. */
  for (k = 0; k < 8; ++k) {
    int x0 = 20 + k * 118, top = H / 2 - (int)(120.0 * 500.0 / distances_m[k]) - 12;
    for (y = top; y < H / 2 + 8; ++y) {
      unsigned char* px = (unsigned char*)scene.data + scene.stride_bytes * y;
      float* d = (float*)((unsigned char*)depth.data + depth.stride_bytes * y);
      for (x = x0; x < x0 + 100; ++x) {
        memcpy(px + 3 * x, colours[k % 4], 3);
        d[x] = (float)distances_m[k];
      }
    }
  }
  if (save(dir, "render_before.png", &scene)) goto done;

  aerial_atmosphere_defaults(&clear);
  clear.turbidity = 1.9;
  hazy = clear;
  hazy.turbidity = 4.36;
  aerial_render_options_defaults(&opt);
  aerial_render_report_defaults(&rep);
  opt.airlight_rgb[0] = 0.75, opt.airlight_rgb[1] = 0.82, opt.airlight_rgb[2] = 0.92;
  for (k = 0; k < 3; ++k) opt.target_airlight_rgb[k] = opt.airlight_rgb[k];

  if (check(aerial_apply(ctx, &clear, &scene, &depth, &out, &opt, &rep), "apply T = 1.9"))
    goto done;
  printf("apply T = 1.9: %lld processed, %lld skipped, skip distance %.1f m\n",
         (long long)rep.pixels_processed, (long long)rep.pixels_skipped, rep.skip_distance_m);
  if (save(dir, "render_after_T1.9.png", &out)) goto done;
  if (check(aerial_transfer(ctx, &clear, &hazy, &out, &depth, &back, &opt, &rep), "transfer"))
    goto done;
  if (save(dir, "render_transfer_T1.9_to_T4.36.png", &back)) goto done;
  if (check(aerial_apply(ctx, &hazy, &scene, &depth, &out, &opt, &rep), "apply T = 4.36"))
    goto done;
  if (save(dir, "render_after_T4.36.png", &out)) goto done;
  if (check(aerial_remove(ctx, &hazy, &out, &depth, &back, &opt, &rep), "remove")) goto done;
  printf("remove T = 4.36: %d pixels beyond the Γ floor %.2f (clamped)\n", rep.pixels_below_floor,
         opt.remove_gamma_floor);
  if (save(dir, "render_removed_T4.36.png", &back)) goto done;
  rc = 0;
done:
  aerial_image_free(&scene);
  aerial_image_free(&depth);
  aerial_image_free(&out);
  aerial_image_free(&back);
  aerial_context_destroy(ctx);
  return rc;
}
