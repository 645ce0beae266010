/* aerial demo: the README's main command. Everything from built-in data:
 *   1. synthesise a Preetham sky at a known turbidity (fisheye, 8-bit sRGB) → sky.png
 *   2. estimate its turbidity back (Eq. 9, LM + RANSAC when needed) and print it against the truth;
 *      measure the airlight I∞ per azimuth from the horizon band of the same frame (a ring of 36
 *      sectors, aerial_airlight_ring_estimate): the haze of a pixel takes the colour of the horizon
 *      in the direction it is seen, not the bright sunward side's
 *   3. attenuation curves Γ_g(s) for several turbidities, with axes, ticks and a legend drawn with
 *      the tiny bitmap font below → attenuation_curves.png
 *   4. the LUT for the estimated T, and the distance×turbidity LUT → lut_distance.exr, ...
 *   5. a built-in scene looking south-west (azimuth 225°, 90° to the right of the sun at 135°): the
 * same sky rendered into the view above mountain ridges from 500 m to 60 km, whose depth varies
 *      smoothly over each ridge face; hazed by Eq. 16 at the estimated T and at a hazier T with the
 *      airlight of the ring at each pixel's azimuth → scene_before.png, scene_after.png,
 *      scene_hazy.png, depth.exr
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

static const double k_deg = 3.14159265358979323846 / 180.0;

/* The scene's camera (step 5): a horizontal view towards VIEW_AZIMUTH_DEG, HFOV_DEG wide. */
#define VIEW_AZIMUTH_DEG 225.0
#define HFOV_DEG 60.0
#define SUN_ZENITH_DEG 40.0
#define SUN_AZIMUTH_DEG 135.0
#define RING_SECTORS 36
#define AIRLIGHT_BAND_DEG 10.0
#define AIRLIGHT_PERCENTILE 95.0

static void plot_point(aerial_image_view* img, int x, int y, rgb8 c) {
  unsigned char* p;
  if (x < 0 || y < 0 || x >= img->width || y >= img->height) return;
  p = (unsigned char*)img->data + img->stride_bytes * y + 3 * x;
  p[0] = c.r;
  p[1] = c.g;
  p[2] = c.b;
}

static void fill_rect(aerial_image_view* img, int x0, int y0, int x1, int y1, rgb8 c) {
  int x, y;
  for (y = y0; y <= y1; ++y)
    for (x = x0; x <= x1; ++x) plot_point(img, x, y, c);
}

/* A line `width` pixels thick (1 or 3); dash > 0 draws dash pixels on, dash off. */
static void plot_line_w(aerial_image_view* img, double x0, double y0, double x1, double y1, rgb8 c,
                        int width, int dash) {
  int steps = (int)(fabs(x1 - x0) + fabs(y1 - y0)) + 1, k, dx, dy, r = width / 2;
  for (k = 0; k <= steps; ++k) {
    double t = (double)k / steps;
    if (dash > 0 && (k / dash) % 2 == 1) continue;
    for (dx = -r; dx <= r; ++dx)
      for (dy = -r; dy <= r; ++dy)
        plot_point(img, (int)lround(x0 + t * (x1 - x0)) + dx, (int)lround(y0 + t * (y1 - y0)) + dy,
                   c);
  }
}

/* A 5×7 bitmap font: rows top to bottom, bit 4 = leftmost column. Enough for the plot's labels. */
typedef struct glyph {
  const char* ch; /* one character (UTF-8: "Γ") */
  unsigned char rows[7];
} glyph;

static const glyph k_font[] = {{"0", {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
                               {"1", {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
                               {"2", {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
                               {"3", {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
                               {"4", {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
                               {"5", {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
                               {"6", {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
                               {"7", {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
                               {"8", {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
                               {"9", {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
                               {".", {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
                               {",", {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}},
                               {":", {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
                               {"-", {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
                               {"=", {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
                               {"(", {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
                               {")", {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
                               {"/", {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}},
                               {"T", {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
                               {"\xCE\x93", {0x1F, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10}}, /* Γ */
                               {"a", {0x00, 0x00, 0x0E, 0x01, 0x0F, 0x11, 0x0F}},
                               {"b", {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x1E}},
                               {"c", {0x00, 0x00, 0x0E, 0x10, 0x10, 0x11, 0x0E}},
                               {"d", {0x01, 0x01, 0x0D, 0x13, 0x11, 0x11, 0x0F}},
                               {"e", {0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E}},
                               {"f", {0x06, 0x09, 0x08, 0x1C, 0x08, 0x08, 0x08}},
                               {"g", {0x00, 0x0F, 0x11, 0x11, 0x0F, 0x01, 0x1E}},
                               {"h", {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11}},
                               {"i", {0x04, 0x00, 0x0C, 0x04, 0x04, 0x04, 0x0E}},
                               {"k", {0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12}},
                               {"l", {0x0C, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
                               {"m", {0x00, 0x00, 0x1A, 0x15, 0x15, 0x11, 0x11}},
                               {"n", {0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11}},
                               {"o", {0x00, 0x00, 0x0E, 0x11, 0x11, 0x11, 0x0E}},
                               {"p", {0x00, 0x00, 0x1E, 0x11, 0x1E, 0x10, 0x10}},
                               {"r", {0x00, 0x00, 0x16, 0x19, 0x10, 0x10, 0x10}},
                               {"s", {0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E}},
                               {"t", {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06}},
                               {"u", {0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x0D}},
                               {"v", {0x00, 0x00, 0x11, 0x11, 0x11, 0x0A, 0x04}},
                               {"w", {0x00, 0x00, 0x11, 0x11, 0x15, 0x15, 0x0A}},
                               {"x", {0x00, 0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11}},
                               {"y", {0x00, 0x00, 0x11, 0x11, 0x0F, 0x01, 0x0E}},
                               {NULL, {0}}};

/* Draws UTF-8 text with its top-left corner at (x, y), each font pixel scale×scale; unknown
 * characters (and spaces) advance without drawing. Returns the width in pixels. */
static int draw_text(aerial_image_view* img, int x, int y, int scale, const char* text, rgb8 c) {
  int x0 = x;
  while (*text) {
    int k, n = ((unsigned char)*text & 0xE0) == 0xC0 ? 2 : 1;
    for (k = 0; k_font[k].ch; ++k)
      if (strncmp(text, k_font[k].ch, (size_t)n) == 0 && (int)strlen(k_font[k].ch) == n) {
        int row, col;
        for (row = 0; row < 7; ++row)
          for (col = 0; col < 5; ++col)
            if (k_font[k].rows[row] & (0x10 >> col))
              fill_rect(img, x + col * scale, y + row * scale, x + (col + 1) * scale - 1,
                        y + (row + 1) * scale - 1, c);
        break;
      }
    x += 6 * scale;
    text += n;
  }
  return x - x0;
}

static int text_width(const char* text, int scale) {
  int n = 0;
  for (; *text; ++text)
    if (((unsigned char)*text & 0xC0) != 0x80) ++n;
  return n * 6 * scale - scale;
}

/* How the demo writes its images (--compression, --png-level). */
static aerial_image_save_options g_save;

static int write_curves(const char* cmd, aerial_context* ctx, double estimated, const char* path) {
  static const double turbidities[] = {1.0, 2.0, 4.0, 8.0, 16.0};
  static const rgb8 colours[] = {
      {30, 30, 30}, {31, 119, 180}, {44, 160, 44}, {255, 127, 14}, {214, 39, 40}};
  const rgb8 black = {0, 0, 0}, grid = {225, 225, 225}, est_colour = {148, 103, 189};
  const int W = 960, H = 540, left = 80, right = 250, top = 50, bottom = 70, scale = 2;
  const int pw = W - left - right, ph = H - top - bottom;
  const double max_km = 30.0;
  aerial_image* owner = NULL;
  aerial_image_view img;
  aerial_atmosphere atm;
  double dist[301], gam[3 * 301];
  char label[64];
  int i, k, x, y;
  aerial_status s =
      cli_image_create(W, H, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_TRANSFER_FUNCTION_SRGB, &owner, &img);
  if (s != AERIAL_OK) return cli_status_error(cmd, s);
  memset(img.data, 255, (size_t)img.stride_bytes * H);
  /* grid, axes, ticks and their numbers: every 5 km, every 0.1 of Γ (numbers every 0.2) */
  for (k = 0; k <= 6; ++k) {
    x = left + (int)lround(pw * k / 6.0); /* every 5 km */
    for (y = top; y < top + ph; ++y) plot_point(&img, x, y, grid);
    plot_line_w(&img, x, top + ph, x, top + ph + 6, black, 1, 0);
    snprintf(label, sizeof label, "%d", k * 5);
    draw_text(&img, x - text_width(label, scale) / 2, top + ph + 12, scale, label, black);
  }
  for (k = 0; k <= 10; ++k) {
    y = top + (int)lround(ph * (1.0 - k / 10.0));
    for (x = left; x < left + pw; ++x) plot_point(&img, x, y, grid);
    plot_line_w(&img, left - (k % 2 ? 4 : 7), y, left, y, black, 1, 0);
    if (k % 2 == 0) {
      snprintf(label, sizeof label, "%.1f", k / 10.0);
      draw_text(&img, left - 12 - text_width(label, scale), y - 7, scale, label, black);
    }
  }
  plot_line_w(&img, left, top, left, top + ph, black, 1, 0);
  plot_line_w(&img, left, top + ph, left + pw, top + ph, black, 1, 0);
  plot_line_w(&img, left + pw, top, left + pw, top + ph, black, 1, 0);
  plot_line_w(&img, left, top, left + pw, top, black, 1, 0);
  draw_text(&img, left + pw / 2 - text_width("distance s (km)", scale) / 2, H - 28, scale,
            "distance s (km)", black);
  draw_text(&img, left - 60, top - 30, scale, "\xCE\x93(s)", black);
  draw_text(&img, left + 40, 14, scale,
            "attenuation \xCE\x93(s), green channel (srgb camera, morales2014)", black);

  aerial_atmosphere_defaults(&atm);
  for (i = 0; i <= 300; ++i) dist[i] = max_km * 1000.0 * i / 300.0;
  for (k = 0; k <= 5; ++k) {
    int legend_y = top + 20 + 30 * k, lx = left + pw + 20;
    rgb8 c = k < 5 ? colours[k] : est_colour;
    atm.turbidity = k < 5 ? turbidities[k] : estimated;
    s = aerial_attenuation_compute(ctx, &atm, 0.0, dist, 301, gam);
    if (s != AERIAL_OK) {
      aerial_image_destroy(owner);
      return cli_status_error(cmd, s);
    }
    for (i = 1; i <= 300; ++i) {
      double x0 = left + pw * (i - 1) / 300.0, x1 = left + pw * i / 300.0;
      double y0 = top + ph * (1.0 - gam[3 * (i - 1) + 1]), y1 = top + ph * (1.0 - gam[3 * i + 1]);
      plot_line_w(&img, x0, y0, x1, y1, c, 3, 0);
    }
    /* legend entry */
    plot_line_w(&img, lx, legend_y, lx + 36, legend_y, c, 3, 0);
    if (k < 5)
      snprintf(label, sizeof label, "T = %g", turbidities[k]);
    else
      snprintf(label, sizeof label, "T = %.2f (fit)", estimated);
    draw_text(&img, lx + 46, legend_y - 7, scale, label, black);
  }
  /* the estimate's curve again, dashed over the others so it stays visible */
  {
    rgb8 white = {255, 255, 255};
    for (i = 1; i <= 300; i += 2) {
      double x0 = left + pw * (i - 1) / 300.0, x1 = left + pw * i / 300.0;
      double y0 = top + ph * (1.0 - gam[3 * (i - 1) + 1]), y1 = top + ph * (1.0 - gam[3 * i + 1]);
      if ((i / 4) % 2) plot_line_w(&img, x0, y0, x1, y1, white, 1, 0);
    }
  }
  /* legend frame */
  plot_line_w(&img, left + pw + 10, top + 4, W - 8, top + 4, black, 1, 0);
  plot_line_w(&img, left + pw + 10, top + 36 + 30 * 5, W - 8, top + 36 + 30 * 5, black, 1, 0);
  plot_line_w(&img, left + pw + 10, top + 4, left + pw + 10, top + 36 + 30 * 5, black, 1, 0);
  plot_line_w(&img, W - 8, top + 4, W - 8, top + 36 + 30 * 5, black, 1, 0);
  s = aerial_image_save(path, &img, &g_save);
  aerial_image_destroy(owner);
  if (s != AERIAL_OK) return cli_status_error(cmd, s);
  printf(
      "  %s: Γ_g(s), 0–%.0f km, T = 1 (black), 2 (blue), 4 (green), 8 (orange), 16 (red), "
      "%.2f fitted (purple, dashed); axes, ticks, legend\n",
      path, max_km, estimated);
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
         layout == AERIAL_LUT_LAYOUT_DISTANCE ? 1 : desc.height, desc.max_distance_m / 1000.0);
  return 0;
}

/* The scene's camera: column x looks at azimuth VIEW_AZIMUTH_DEG + (x + 0.5 − W/2)/ppd degrees,
 * row y at elevation (horizon_row − y − 0.5)/ppd degrees (ppd = W/HFOV_DEG pixels per degree). */
typedef struct scene_camera {
  int width, height;
  double ppd, horizon_row;
} scene_camera;

static double scene_azimuth_deg(const scene_camera* cam, int x) {
  double a = fmod(VIEW_AZIMUTH_DEG + (x + 0.5 - cam->width / 2.0) / cam->ppd, 360.0);
  return a < 0 ? a + 360.0 : a;
}

static double scene_elevation_deg(const scene_camera* cam, int y) {
  return (cam->horizon_row - y - 0.5) / cam->ppd;
}

/* Bilinear sample of an RGB32F equirectangular panorama (top row zenith, left edge north). */
static void sample_panorama(const aerial_image_view* pano, double azimuth_deg, double elevation_deg,
                            float out[3]) {
  double u = azimuth_deg / 360.0 * pano->width - 0.5,
         v = (90.0 - elevation_deg) / 180.0 * pano->height - 0.5;
  int x0 = (int)floor(u), y0 = (int)floor(v), c, j, i;
  double fx = u - x0, fy = v - y0;
  for (c = 0; c < 3; ++c) out[c] = 0.0f;
  for (j = 0; j <= 1; ++j)
    for (i = 0; i <= 1; ++i) {
      int xx = ((x0 + i) % pano->width + pano->width) % pano->width;
      int yy = y0 + j < 0 ? 0 : (y0 + j >= pano->height ? pano->height - 1 : y0 + j);
      const float* p =
          (const float*)((const unsigned char*)pano->data + pano->stride_bytes * yy) + 3 * xx;
      double w = (i ? fx : 1 - fx) * (j ? fy : 1 - fy);
      for (c = 0; c < 3; ++c) out[c] += (float)(w * p[c]);
    }
}

/* A procedural landscape under the demo's sky. The sky is the same Preetham sky as sky.png (true
 * T, same sun and exposure), rendered into an equirectangular panorama and seen through the scene
 * camera; it gets depth +inf (no geometry: left untouched). Below it, seven mountain ridges at 60,
 * 30, 15, 7, 3, 1.2 and 0.5 km. A ridge's distance is smooth over its face: the top of the
 * skyline is at the ridge's distance, and the face comes nearer further below it, to 60 % of it
 * (depth = D·(0.6 + 0.4·e^{(e − e_top)/6°}) for a ray at elevation e under a skyline at e_top),
 * so the depth is a continuous function of the pixel within each ridge and jumps only where a
 * nearer ridge hides a farther one. view_azimuth gets each pixel's azimuth (radians). */
static int make_scene(const char* cmd, double turbidity, aerial_image* images[3],
                      aerial_image_view* img, aerial_image_view* depth,
                      aerial_image_view* view_azimuth) {
  static const double ridge_m[] = {60000, 30000, 15000, 7000, 3000, 1200, 500};
  /* skyline elevation (degrees) of ridge k: level + amplitude·(two smooth waves) */
  static const double level_deg[] = {1.2, 0.3, -0.9, -2.4, -4.3, -6.8, -9.8};
  static const double amp_deg[] = {2.6, 2.4, 2.2, 2.1, 2.0, 2.0, 1.8};
  static const float base[][3] = {
      {0.16f, 0.18f, 0.12f}, {0.17f, 0.20f, 0.10f}, {0.15f, 0.19f, 0.09f}, {0.19f, 0.18f, 0.11f},
      {0.12f, 0.19f, 0.08f}, {0.20f, 0.18f, 0.11f}, {0.09f, 0.15f, 0.06f}};
  const int W = 960, H = 540, nr = 7, PW = 2880, PH = 1440;
  scene_camera cam = {W, H, W / HFOV_DEG, 0.42 * H};
  aerial_sky_render_desc desc;
  aerial_projection proj;
  aerial_image* pano_image = NULL;
  aerial_image_view pano = {0};
  int x, y, k;
  aerial_status s = cli_image_create(W, H, AERIAL_PIXEL_FORMAT_RGB32F,
                                     AERIAL_TRANSFER_FUNCTION_LINEAR, &images[0], img);
  if (s == AERIAL_OK)
    s = cli_image_create(W, H, AERIAL_PIXEL_FORMAT_R32F, AERIAL_TRANSFER_FUNCTION_LINEAR,
                         &images[1], depth);
  if (s == AERIAL_OK)
    s = cli_image_create(W, H, AERIAL_PIXEL_FORMAT_R32F, AERIAL_TRANSFER_FUNCTION_LINEAR,
                         &images[2], view_azimuth);
  if (s == AERIAL_OK)
    s = cli_image_create(PW, PH, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR,
                         &pano_image, &pano);
  if (s != AERIAL_OK) return cli_status_error(cmd, s);
  aerial_projection_defaults(&proj);
  proj.kind = AERIAL_PROJECTION_KIND_EQUIRECTANGULAR;
  proj.width = PW;
  proj.height = PH;
  aerial_sky_render_desc_defaults(&desc);
  desc.turbidity = turbidity;
  desc.sun.zenith_rad = SUN_ZENITH_DEG * k_deg;
  desc.sun.azimuth_rad = SUN_AZIMUTH_DEG * k_deg;
  desc.projection = &proj;
  s = aerial_sky_render(&desc, &pano, NULL);
  if (s != AERIAL_OK) {
    aerial_image_destroy(pano_image);
    return cli_status_error(cmd, s);
  }
  for (y = 0; y < H; ++y) {
    float* row = (float*)((unsigned char*)img->data + img->stride_bytes * y);
    float* drow = (float*)((unsigned char*)depth->data + depth->stride_bytes * y);
    float* arow = (float*)((unsigned char*)view_azimuth->data + view_azimuth->stride_bytes * y);
    double e = scene_elevation_deg(&cam, y);
    for (x = 0; x < W; ++x) {
      double az = scene_azimuth_deg(&cam, x), e_top = 0;
      int hit = -1;
      arow[x] = (float)(az * k_deg);
      for (k = 0; k < nr; ++k) {
        /* ridge k's skyline, a smooth function of the azimuth; nearer ridges sit lower */
        double t = level_deg[k] +
                   amp_deg[k] * (0.55 + 0.45 * sin(az * (0.21 + 0.13 * k) * k_deg * 10 + 1.7 * k)) +
                   0.35 * amp_deg[k] * sin(az * (0.9 + 0.37 * k) * k_deg * 10 + 0.6 * k);
        if (e <= t) {
          hit = k;
          e_top = t;
        }
      }
      if (hit < 0) {
        sample_panorama(&pano, az, e, row + 3 * x);
        drow[x] = INFINITY;
      } else {
        /* lit from the sun's side (east-south-east, to the left of this view): a gentle shading
         * by height under the skyline and a slow variation along the ridge */
        double under = (e_top - e) / 4.0;
        double shade =
            0.70 + 0.30 * exp(-under) + 0.08 * sin(az * 0.9 + 2.1 * hit) * sin(e * 1.3 + hit);
        row[3 * x + 0] = (float)(base[hit][0] * shade);
        row[3 * x + 1] = (float)(base[hit][1] * shade);
        row[3 * x + 2] = (float)(base[hit][2] * shade);
        drow[x] = (float)(ridge_m[hit] * (0.6 + 0.4 * exp((e - e_top) / 6.0)));
      }
    }
  }
  aerial_image_destroy(pano_image);
  return 0;
}

static int haze_scene(const char* cmd, aerial_context* ctx, double turbidity, const float* ring,
                      const aerial_image_view* scene, const aerial_image_view* depth,
                      const aerial_image_view* view_azimuth, const char* path) {
  aerial_image* out_image = NULL;
  aerial_image_view out;
  aerial_atmosphere atm;
  aerial_render_options opt;
  aerial_render_report report;
  aerial_status s;
  aerial_atmosphere_defaults(&atm);
  atm.turbidity = turbidity;
  aerial_render_options_defaults(&opt);
  opt.airlight_ring_rgb = ring;
  opt.airlight_ring_count = RING_SECTORS;
  opt.view_azimuth = view_azimuth;
  aerial_render_report_defaults(&report);
  if ((s = cli_image_create(scene->width, scene->height, scene->format, scene->transfer, &out_image,
                            &out)) != AERIAL_OK)
    return cli_status_error(cmd, s);
  s = aerial_render_apply(ctx, &atm, scene, depth, &out, &opt, &report);
  if (s == AERIAL_OK) s = aerial_image_save(path, &out, &g_save);
  aerial_image_destroy(out_image);
  if (s != AERIAL_OK) return cli_status_error(cmd, s);
  printf(
      "  %s: Eq. 16 at T = %.3f, airlight of the ring at each pixel's azimuth; %lld pixels hazed, "
      "%lld skipped (sky or nearer than %.0f m)\n",
      path, turbidity, (long long)report.pixels_processed, (long long)report.pixels_skipped,
      report.skip_distance_m);
  return 0;
}

/* The ring's airlight at an azimuth (degrees), interpolated between sector centres as the render
 * kernels do. */
static void ring_at(const float* ring, double azimuth_deg, double rgb[3]) {
  double u = fmod(azimuth_deg / 360.0 * RING_SECTORS, RING_SECTORS);
  int k0 = (int)floor(u), k1 = (k0 + 1) % RING_SECTORS, c;
  double f = u - k0;
  for (c = 0; c < 3; ++c) rgb[c] = (1 - f) * ring[3 * k0 + c] + f * ring[3 * k1 + c];
}

static int sky_and_estimate(const char* cmd, const char* dir, double truth, double* estimate,
                            float ring[3 * RING_SECTORS]) {
  aerial_sky_render_desc desc;
  aerial_projection proj;
  aerial_image* sky_image = NULL;
  aerial_image_view sky;
  aerial_estimate_options opt;
  aerial_estimate_result res;
  char path[4096];
  double lmax = 0, band_all[3] = {0, 0, 0}, view[3], sunward[3];
  aerial_status s;
  aerial_projection_defaults(&proj);
  proj.width = proj.height = 512;
  aerial_sky_render_desc_defaults(&desc);
  desc.turbidity = truth;
  desc.sun.zenith_rad = SUN_ZENITH_DEG * k_deg;
  desc.sun.azimuth_rad = SUN_AZIMUTH_DEG * k_deg;
  desc.projection = &proj;
  if ((s = cli_image_create(512, 512, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_TRANSFER_FUNCTION_SRGB,
                            &sky_image, &sky)) != AERIAL_OK)
    return cli_status_error(cmd, s);
  s = aerial_sky_render(&desc, &sky, &lmax);
  snprintf(path, sizeof path, "%s/sky.png", dir);
  if (s == AERIAL_OK) s = aerial_image_save(path, &sky, &g_save);
  if (s != AERIAL_OK) {
    aerial_image_destroy(sky_image);
    return cli_status_error(cmd, s);
  }
  printf(
      "  %s: Preetham sky, T = %.2f, sun zenith %.0f°, azimuth %.0f° (fisheye, north up, east "
      "left)\n",
      path, truth, SUN_ZENITH_DEG, SUN_AZIMUTH_DEG);
  aerial_estimate_options_defaults(&opt);
  aerial_estimate_result_defaults(&res);
  s = aerial_turbidity_estimate(&sky, &proj, desc.sun, &opt, &res);
  if (s == AERIAL_OK)
    s = aerial_airlight_ring_estimate(&sky, &proj, AIRLIGHT_BAND_DEG * k_deg, AIRLIGHT_PERCENTILE,
                                      RING_SECTORS, ring);
  if (s == AERIAL_OK)
    s = aerial_airlight_estimate(&sky, &proj, AIRLIGHT_BAND_DEG * k_deg, AIRLIGHT_PERCENTILE,
                                 band_all);
  aerial_image_destroy(sky_image);
  if (s != AERIAL_OK) return cli_status_error(cmd, s);
  printf(
      "  estimated turbidity %.4f ± %.4f (truth %.2f, error %+.2f %%) from %lld samples, %lld "
      "iterations%s\n",
      res.turbidity, res.turbidity_sigma, truth, 100.0 * (res.turbidity - truth) / truth,
      (long long)res.samples_used, (long long)res.iterations, res.robust_used ? ", RANSAC" : "");
  *estimate = res.turbidity;
  ring_at(ring, VIEW_AZIMUTH_DEG, view);
  ring_at(ring, SUN_AZIMUTH_DEG, sunward);
  printf(
      "  airlight I∞: %.0fth percentile of the horizon band (elevation 0–%.0f°) of sky.png in %d "
      "azimuth sectors (aerial_airlight_ring_estimate); each scene pixel takes the ring's value at "
      "its own azimuth\n",
      AIRLIGHT_PERCENTILE, AIRLIGHT_BAND_DEG, RING_SECTORS);
  printf("    towards the scene (azimuth %.0f°): (%.3f, %.3f, %.3f) linear\n", VIEW_AZIMUTH_DEG,
         view[0], view[1], view[2]);
  printf(
      "    for comparison, sunward (azimuth %.0f°): (%.3f, %.3f, %.3f); the whole band at once: "
      "(%.3f, %.3f, %.3f), dominated by the bright sunward side\n",
      SUN_AZIMUTH_DEG, sunward[0], sunward[1], sunward[2], band_all[0], band_all[1], band_all[2]);
  return 0;
}

static const cli_flag_spec k_demo_flags[] = {
    {"-o", CLI_TEXT, "DIR", "folder for the images and LUTs", "aerial-demo", NULL},
    CLI_FLAGS_INCLUDE(cli_image_save_flags),
    CLI_FLAGS_END};

static const cli_command k_demo = {
    "demo", "demo [-o DIR] [flags]", k_demo_flags,
    "Runs the whole pipeline on built-in data and writes images into DIR.\n", NULL};

int cmd_demo(int argc, char** argv) {
  const char* cmd = "demo";
  const char* dir;
  char path[4096];
  aerial_context* ctx = NULL;
  aerial_status s;
  int rc;
  const double truth_turbidity = 4.36;
  double estimated = 0;
  float ring[3 * RING_SECTORS];
  aerial_image_view scene = {0}, depth = {0}, view_azimuth = {0};
  aerial_image* images[3] = {NULL, NULL, NULL}; /* scene, depth, view_azimuth */
  if ((rc = cli_begin(&k_demo, argc, argv)) != CLI_CONTINUE) return rc;
  dir = cli_flag(argc, argv, "-o");
  if (!dir) dir = cli_find_flag(&k_demo, "-o")->def;
  if ((rc = cli_parse_image_save(cmd, argc, argv, &g_save))) return rc;
  mkdir(dir, 0755);
  if ((s = aerial_context_create(NULL, &ctx)) != AERIAL_OK) return cli_status_error(cmd, s);
  printf("aerial %s demo → %s/\n", aerial_version_string(), dir);
  if ((rc = sky_and_estimate(cmd, dir, truth_turbidity, &estimated, ring))) goto done;
  snprintf(path, sizeof path, "%s/attenuation_curves.png", dir);
  if ((rc = write_curves(cmd, ctx, estimated, path))) goto done;
  snprintf(path, sizeof path, "%s/lut_distance.exr", dir);
  if ((rc = write_lut(cmd, ctx, AERIAL_LUT_LAYOUT_DISTANCE, estimated, path))) goto done;
  snprintf(path, sizeof path, "%s/lut_distance_turbidity.exr", dir);
  if ((rc = write_lut(cmd, ctx, AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY, estimated, path))) goto done;
  if ((rc = make_scene(cmd, truth_turbidity, images, &scene, &depth, &view_azimuth))) goto done;
  snprintf(path, sizeof path, "%s/scene_before.png", dir);
  if ((s = aerial_image_save(path, &scene, &g_save)) != AERIAL_OK) {
    rc = cli_status_error(cmd, s);
    goto done;
  }
  snprintf(path, sizeof path, "%s/depth.exr", dir);
  if ((s = aerial_image_save(path, &depth, &g_save)) != AERIAL_OK) {
    rc = cli_status_error(cmd, s);
    goto done;
  }
  printf(
      "  %s/scene_before.png, %s/depth.exr: built-in scene looking towards azimuth %.0f° (%.0f° "
      "wide) under the same sky, ridges at 0.5–60 km, depth smooth over each ridge face\n",
      dir, dir, VIEW_AZIMUTH_DEG, HFOV_DEG);
  snprintf(path, sizeof path, "%s/scene_after.png", dir);
  if ((rc = haze_scene(cmd, ctx, estimated, ring, &scene, &depth, &view_azimuth, path))) goto done;
  snprintf(path, sizeof path, "%s/scene_hazy.png", dir);
  if ((rc = haze_scene(cmd, ctx, 10.0, ring, &scene, &depth, &view_azimuth, path))) goto done;
done:
  aerial_image_destroy(images[0]);
  aerial_image_destroy(images[1]);
  aerial_image_destroy(images[2]);
  aerial_context_destroy(ctx);
  return rc;
}
