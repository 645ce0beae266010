/* aerial demo: the README's main command. Everything from built-in data:
 *   1. attenuation curves Γ_g(s) for several turbidities → attenuation_curves.png
 *   2. the distance LUT and the distance×turbidity LUT → lut_distance.exr, lut_distance_turbidity.exr
 * (Sky synthesis, estimation and applying haze to a scene join as those capabilities land.) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "commands.h"

typedef struct rgb8 {
  unsigned char r, g, b;
} rgb8;

static void plot_point(aerial_image_view* img, int x, int y, rgb8 c) {
  unsigned char* p;
  if (x < 0 || y < 0 || x >= img->width || y >= img->height) return;
  p = (unsigned char*)img->data + img->stride_bytes * y + 3 * x;
  p[0] = c.r;
  p[1] = c.g;
  p[2] = c.b;
}

static void plot_line(aerial_image_view* img, double x0, double y0, double x1, double y1, rgb8 c) {
  int steps = (int)(fabs(x1 - x0) + fabs(y1 - y0)) + 1, k, dx, dy;
  for (k = 0; k <= steps; ++k) {
    double t = (double)k / steps;
    for (dx = -1; dx <= 1; ++dx)
      for (dy = -1; dy <= 1; ++dy)
        plot_point(img, (int)(x0 + t * (x1 - x0)) + dx, (int)(y0 + t * (y1 - y0)) + dy, c);
  }
}

static int write_curves(const char* cmd, aerial_context* ctx, const char* path) {
  static const double turbidities[] = {1.0, 2.0, 4.0, 8.0, 16.0};
  static const rgb8 colours[] = {{30, 30, 30}, {31, 119, 180}, {44, 160, 44}, {255, 127, 14}, {214, 39, 40}};
  const int W = 900, H = 450, left = 60, right = 20, top = 20, bottom = 40;
  const double max_km = 60.0;
  aerial_image_view img;
  aerial_atmosphere atm;
  double dist[301], gam[3 * 301];
  int i, k, x, y;
  aerial_status s = aerial_image_allocate(W, H, AERIAL_PIXEL_RGB8, AERIAL_TRANSFER_SRGB, &img);
  if (s != AERIAL_OK) return cli_status_error(cmd, s);
  memset(img.data, 255, (size_t)img.stride_bytes * H);
  /* axes and a 10 km / 0.1 grid */
  for (k = 0; k <= 6; ++k) {
    x = left + (int)((W - left - right) * k / 6.0);
    for (y = top; y < H - bottom; ++y) plot_point(&img, x, y, (rgb8){225, 225, 225});
  }
  for (k = 0; k <= 10; ++k) {
    y = top + (int)((H - top - bottom) * k / 10.0);
    for (x = left; x < W - right; ++x) plot_point(&img, x, y, (rgb8){225, 225, 225});
  }
  plot_line(&img, left, top, left, H - bottom, (rgb8){0, 0, 0});
  plot_line(&img, left, H - bottom, W - right, H - bottom, (rgb8){0, 0, 0});
  aerial_atmosphere_defaults(&atm);
  for (i = 0; i <= 300; ++i) dist[i] = max_km * 1000.0 * i / 300.0;
  for (k = 0; k < 5; ++k) {
    atm.turbidity = turbidities[k];
    s = aerial_attenuation(ctx, &atm, 0.0, dist, 301, gam);
    if (s != AERIAL_OK) {
      aerial_image_free(&img);
      return cli_status_error(cmd, s);
    }
    for (i = 1; i <= 300; ++i) {
      double x0 = left + (W - left - right) * (i - 1) / 300.0, x1 = left + (W - left - right) * i / 300.0;
      double y0 = top + (H - top - bottom) * (1.0 - gam[3 * (i - 1) + 1]);
      double y1 = top + (H - top - bottom) * (1.0 - gam[3 * i + 1]);
      plot_line(&img, x0, y0, x1, y1, colours[k]);
    }
  }
  s = aerial_image_save(path, &img);
  aerial_image_free(&img);
  if (s != AERIAL_OK) return cli_status_error(cmd, s);
  printf("  %s: Γ_g(s), 0–%.0f km, T = 1 (black), 2 (blue), 4 (green), 8 (orange), 16 (red)\n", path, max_km);
  return 0;
}

static int write_lut(const char* cmd, aerial_context* ctx, int32_t layout, double turbidity, const char* path) {
  aerial_lut_desc desc;
  aerial_atmosphere atm;
  uint64_t bytes = 0;
  void* texels;
  aerial_status s;
  aerial_lut_desc_defaults(&desc);
  aerial_atmosphere_defaults(&atm);
  desc.layout = layout;
  atm.turbidity = turbidity;
  if ((s = aerial_lut_size_bytes(&desc, &bytes)) != AERIAL_OK) return cli_status_error(cmd, s);
  texels = malloc((size_t)bytes);
  if (!texels) return CLI_EXIT_FAILURE;
  s = aerial_lut_fill(ctx, &atm, &desc, texels, bytes);
  if (s == AERIAL_OK) s = aerial_lut_write_exr(&desc, texels, path);
  free(texels);
  if (s != AERIAL_OK) return cli_status_error(cmd, s);
  printf("  %s: %s LUT %dx%d, 0–%.0f km\n", path, aerial_lut_layout_name(layout), desc.width,
         layout == AERIAL_LUT_DISTANCE ? 1 : desc.height, desc.max_distance_m / 1000.0);
  return 0;
}

int cmd_demo(int argc, char** argv) {
  const char* cmd = "demo";
  static const char* const flags[] = {"-o", "--help", NULL};
  const char* dir = cli_flag(argc, argv, "-o");
  char path[4096];
  aerial_context* ctx = NULL;
  aerial_status s;
  int rc;
  const double truth_turbidity = 2.5;
  if (cli_has(argc, argv, "--help")) {
    printf("usage: aerial demo [-o DIR]\nRuns the whole pipeline on built-in data and writes images into DIR "
           "(default ./aerial-demo).\n");
    return 0;
  }
  if ((rc = cli_check_flags(cmd, argc, argv, flags))) return rc;
  if (!dir) dir = "aerial-demo";
  mkdir(dir, 0755);
  if ((s = aerial_context_create(NULL, &ctx)) != AERIAL_OK) return cli_status_error(cmd, s);
  printf("aerial %s demo → %s/\n", aerial_version_string(), dir);
  snprintf(path, sizeof path, "%s/attenuation_curves.png", dir);
  if ((rc = write_curves(cmd, ctx, path))) goto done;
  snprintf(path, sizeof path, "%s/lut_distance.exr", dir);
  if ((rc = write_lut(cmd, ctx, AERIAL_LUT_DISTANCE, truth_turbidity, path))) goto done;
  snprintf(path, sizeof path, "%s/lut_distance_turbidity.exr", dir);
  if ((rc = write_lut(cmd, ctx, AERIAL_LUT_DISTANCE_TURBIDITY, truth_turbidity, path))) goto done;
done:
  aerial_context_destroy(ctx);
  return rc;
}
