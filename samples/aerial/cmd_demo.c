/* aerial demo: the README's main command. Everything from built-in data:
 *   1. synthesise a Preetham sky at a known turbidity (fisheye, 8-bit sRGB) → sky.png
 *   2. estimate its turbidity back (Eq. 9, LM + RANSAC when needed) and the airlight; print vs
 * truth
 *   3. attenuation curves Γ_g(s) for several turbidities → attenuation_curves.png
 *   4. the LUT for the estimated T, and the distance×turbidity LUT → lut_distance.exr, ...
 *   5. a built-in scene (mountain ridges 500 m to 60 km, with a depth map) hazed by Eq. 16 at the
 *      estimated T and at a hazier T → scene_before.png, scene_after.png, scene_hazy.png, depth.exr
 */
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
  static const rgb8 colours[] = {
      {30, 30, 30}, {31, 119, 180}, {44, 160, 44}, {255, 127, 14}, {214, 39, 40}};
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
      double x0 = left + (W - left - right) * (i - 1) / 300.0,
             x1 = left + (W - left - right) * i / 300.0;
      double y0 = top + (H - top - bottom) * (1.0 - gam[3 * (i - 1) + 1]);
      double y1 = top + (H - top - bottom) * (1.0 - gam[3 * i + 1]);
      plot_line(&img, x0, y0, x1, y1, colours[k]);
    }
  }
  s = aerial_image_save(path, &img);
  aerial_image_free(&img);
  if (s != AERIAL_OK) return cli_status_error(cmd, s);
  printf("  %s: Γ_g(s), 0–%.0f km, T = 1 (black), 2 (blue), 4 (green), 8 (orange), 16 (red)\n",
         path, max_km);
  return 0;
}

static int write_lut(const char* cmd, aerial_context* ctx, int32_t layout, double turbidity,
                     const char* path) {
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

/* A procedural landscape: sky above, then ridges whose distance grows towards the horizon. Each
 * ridge row gets a distance in metres; the sky gets +inf (no geometry: left untouched). */
static int make_scene(const char* cmd, const double airlight[3], aerial_image_view* img,
                      aerial_image_view* depth) {
  static const double ridge_m[] = {60000, 30000, 15000, 7000, 3000, 1200, 500};
  static const float base[][3] = {
      {0.18f, 0.22f, 0.12f}, {0.20f, 0.26f, 0.10f}, {0.16f, 0.20f, 0.09f}, {0.22f, 0.19f, 0.12f},
      {0.13f, 0.21f, 0.08f}, {0.24f, 0.20f, 0.13f}, {0.10f, 0.16f, 0.06f}};
  const int W = 960, H = 540, nr = 7;
  int x, y, k;
  aerial_status s = aerial_image_allocate(W, H, AERIAL_PIXEL_RGB32F, AERIAL_TRANSFER_LINEAR, img);
  if (s == AERIAL_OK)
    s = aerial_image_allocate(W, H, AERIAL_PIXEL_R32F, AERIAL_TRANSFER_LINEAR, depth);
  if (s != AERIAL_OK) return cli_status_error(cmd, s);
  for (y = 0; y < H; ++y) {
    float* row = (float*)((unsigned char*)img->data + img->stride_bytes * y);
    float* drow = (float*)((unsigned char*)depth->data + depth->stride_bytes * y);
    for (x = 0; x < W; ++x) {
      int hit = -1;
      for (k = 0; k < nr; ++k) {
        /* ridge k's skyline: nearer ridges sit lower and are taller */
        double top = H * (0.30 + 0.07 * k) -
                     (40 + 12 * k) * (0.5 + 0.5 * sin(x * (0.004 + 0.003 * k) + 1.7 * k)) -
                     (10 + 4 * k) * sin(x * 0.031 * (k + 1) + k);
        if (y >= top) hit = k;
      }
      if (hit < 0) {
        /* zenith blue fading into the measured airlight at the horizon */
        double t = fmin(1.0, (double)y / (H * 0.45));
        row[3 * x + 0] = (float)((1 - t) * 0.30 + t * airlight[0]);
        row[3 * x + 1] = (float)((1 - t) * 0.45 + t * airlight[1]);
        row[3 * x + 2] = (float)((1 - t) * 0.85 + t * airlight[2]);
        drow[x] = INFINITY;
      } else {
        double shade = 0.75 + 0.25 * sin(x * 0.05 + y * 0.11 + hit);
        row[3 * x + 0] = (float)(base[hit][0] * shade);
        row[3 * x + 1] = (float)(base[hit][1] * shade);
        row[3 * x + 2] = (float)(base[hit][2] * shade);
        drow[x] = (float)(ridge_m[hit] * (1.0 + 0.002 * (y % 50)));
      }
    }
  }
  return 0;
}

static int haze_scene(const char* cmd, aerial_context* ctx, double turbidity,
                      const double airlight[3], const aerial_image_view* scene,
                      const aerial_image_view* depth, const char* path) {
  aerial_image_view out;
  aerial_atmosphere atm;
  aerial_render_options opt;
  aerial_render_report report;
  aerial_status s;
  aerial_atmosphere_defaults(&atm);
  atm.turbidity = turbidity;
  aerial_render_options_defaults(&opt);
  opt.airlight_rgb[0] = airlight[0];
  opt.airlight_rgb[1] = airlight[1];
  opt.airlight_rgb[2] = airlight[2];
  aerial_render_report_defaults(&report);
  if ((s = aerial_image_allocate(scene->width, scene->height, scene->format, scene->transfer,
                                 &out)) != AERIAL_OK)
    return cli_status_error(cmd, s);
  s = aerial_apply(ctx, &atm, scene, depth, &out, &opt, &report);
  if (s == AERIAL_OK) s = aerial_image_save(path, &out);
  aerial_image_free(&out);
  if (s != AERIAL_OK) return cli_status_error(cmd, s);
  printf(
      "  %s: Eq. 16 at T = %.3f, airlight (%.2f, %.2f, %.2f); %lld pixels hazed, %lld skipped (sky "
      "or nearer "
      "than %.0f m)\n",
      path, turbidity, airlight[0], airlight[1], airlight[2], (long long)report.pixels_processed,
      (long long)report.pixels_skipped, report.skip_distance_m);
  return 0;
}

static int sky_and_estimate(const char* cmd, const char* dir, double truth, double* estimate,
                            double airlight[3]) {
  const double deg = 3.14159265358979323846 / 180.0;
  aerial_sky_render_desc desc;
  aerial_projection proj;
  aerial_image_view sky;
  aerial_estimate_options opt;
  aerial_estimate_result res;
  char path[4096];
  double lmax = 0;
  aerial_status s;
  aerial_projection_defaults(&proj);
  proj.width = proj.height = 512;
  aerial_sky_render_desc_defaults(&desc);
  desc.turbidity = truth;
  desc.sun.zenith_rad = 40.0 * deg;
  desc.sun.azimuth_rad = 135.0 * deg;
  desc.projection = &proj;
  if ((s = aerial_image_allocate(512, 512, AERIAL_PIXEL_RGB8, AERIAL_TRANSFER_SRGB, &sky)) !=
      AERIAL_OK)
    return cli_status_error(cmd, s);
  s = aerial_sky_render(&desc, &sky, &lmax);
  snprintf(path, sizeof path, "%s/sky.png", dir);
  if (s == AERIAL_OK) s = aerial_image_save(path, &sky);
  if (s != AERIAL_OK) {
    aerial_image_free(&sky);
    return cli_status_error(cmd, s);
  }
  printf(
      "  %s: Preetham sky, T = %.2f, sun zenith 40°, azimuth 135° (fisheye, north up, east left)\n",
      path, truth);
  aerial_estimate_options_defaults(&opt);
  aerial_estimate_result_defaults(&res);
  s = aerial_estimate_turbidity(&sky, &proj, desc.sun, &opt, &res);
  if (s == AERIAL_OK && !(res.flags & AERIAL_ESTIMATE_AIRLIGHT_SET))
    s = aerial_airlight_estimate(&sky, &proj, 10.0 * deg, 95.0, res.airlight_rgb);
  aerial_image_free(&sky);
  if (s != AERIAL_OK) return cli_status_error(cmd, s);
  printf(
      "  estimated turbidity %.4f ± %.4f (truth %.2f, error %+.2f %%) from %d samples, %d "
      "iterations%s\n",
      res.turbidity, res.turbidity_sigma, truth, 100.0 * (res.turbidity - truth) / truth,
      res.samples_used, res.iterations, res.robust_used ? ", RANSAC" : "");
  *estimate = res.turbidity;
  airlight[0] = res.airlight_rgb[0];
  airlight[1] = res.airlight_rgb[1];
  airlight[2] = res.airlight_rgb[2];
  printf("  airlight from the horizon band: (%.3f, %.3f, %.3f) linear\n", airlight[0], airlight[1],
         airlight[2]);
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
  const double truth_turbidity = 4.36;
  double estimated = 0, airlight[3] = {1, 1, 1};
  aerial_image_view scene = {0}, depth = {0};
  if (cli_has(argc, argv, "--help")) {
    printf(
        "usage: aerial demo [-o DIR]\nRuns the whole pipeline on built-in data and writes images "
        "into DIR "
        "(default ./aerial-demo).\n");
    return 0;
  }
  if ((rc = cli_check_flags(cmd, argc, argv, flags))) return rc;
  if (!dir) dir = "aerial-demo";
  mkdir(dir, 0755);
  if ((s = aerial_context_create(NULL, &ctx)) != AERIAL_OK) return cli_status_error(cmd, s);
  printf("aerial %s demo → %s/\n", aerial_version_string(), dir);
  if ((rc = sky_and_estimate(cmd, dir, truth_turbidity, &estimated, airlight))) goto done;
  snprintf(path, sizeof path, "%s/attenuation_curves.png", dir);
  if ((rc = write_curves(cmd, ctx, path))) goto done;
  snprintf(path, sizeof path, "%s/lut_distance.exr", dir);
  if ((rc = write_lut(cmd, ctx, AERIAL_LUT_DISTANCE, estimated, path))) goto done;
  snprintf(path, sizeof path, "%s/lut_distance_turbidity.exr", dir);
  if ((rc = write_lut(cmd, ctx, AERIAL_LUT_DISTANCE_TURBIDITY, estimated, path))) goto done;
  if ((rc = make_scene(cmd, airlight, &scene, &depth))) goto done;
  snprintf(path, sizeof path, "%s/scene_before.png", dir);
  if ((s = aerial_image_save(path, &scene)) != AERIAL_OK) {
    rc = cli_status_error(cmd, s);
    goto done;
  }
  snprintf(path, sizeof path, "%s/depth.exr", dir);
  if ((s = aerial_image_save(path, &depth)) != AERIAL_OK) {
    rc = cli_status_error(cmd, s);
    goto done;
  }
  printf("  %s/scene_before.png, %s/depth.exr: built-in scene, ridges at 0.5–60 km\n", dir, dir);
  snprintf(path, sizeof path, "%s/scene_after.png", dir);
  if ((rc = haze_scene(cmd, ctx, estimated, airlight, &scene, &depth, path))) goto done;
  snprintf(path, sizeof path, "%s/scene_hazy.png", dir);
  if ((rc = haze_scene(cmd, ctx, 10.0, airlight, &scene, &depth, path))) goto done;
done:
  aerial_image_free(&scene);
  aerial_image_free(&depth);
  aerial_context_destroy(ctx);
  return rc;
}
