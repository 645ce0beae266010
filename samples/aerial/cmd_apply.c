/* aerial apply / remove / transfer: Eq. 16, its inverse and Eq. 18 on an image with a depth map. */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "commands.h"

#define PI 3.14159265358979323846

enum render_kind { RENDER_APPLY, RENDER_REMOVE, RENDER_TRANSFER };

static int render_defaults(const char* flag, char* buf, size_t cap) {
  aerial_render_options o;
  aerial_render_options_defaults(&o);
  if (strcmp(flag, "--gamma-floor") == 0) return snprintf(buf, cap, "%g", o.remove_gamma_floor) > 0;
  return 0;
}

/* The flags apply and remove share; remove adds the floor ones. */
static const cli_flag_spec k_haze_flags[] = {
    {"--depth", CLI_TEXT, "DEPTH.exr", "depth map, metres (0 or +inf: no geometry)", NULL, NULL},
    {"--turbidity", CLI_NUMBER, "T", "turbidity", NULL, NULL},
    CLI_FLAGS_INCLUDE(cli_atmosphere_flags),
    CLI_FLAGS_INCLUDE(cli_camera_flags),
    {"--airlight", CLI_TEXT, "R,G,B", "airlight, linear RGB (0-1 for 8-bit images)", NULL, NULL},
    {"--sky", CLI_TEXT, "SKYIMAGE", "measure the airlight from this sky frame's horizon band", NULL,
     NULL},
    CLI_FLAGS_INCLUDE(cli_projection_flags),
    {"--sky-band-deg", CLI_NUMBER, "B", "with --sky: the horizon band's height", "10", NULL},
    CLI_FLAGS_END};
static const cli_flag_spec k_common_flags[] = {
    {"--mask", CLI_TEXT, "MASK", "image whose first channel is 0 where pixels are left alone", NULL,
     NULL},
    {"--exact", CLI_SWITCH, NULL, "Γ per pixel from Eq. 17 instead of the cached table", NULL,
     NULL},
    {"--threads", CLI_INTEGER, "N", "worker threads, 0 = all cores", "0", NULL},
    {"-o", CLI_TEXT, "OUT", "output image (by extension)", NULL, NULL},
    CLI_FLAGS_INCLUDE(cli_image_save_flags),
    CLI_FLAGS_INCLUDE(cli_json_flag),
    CLI_FLAGS_END};
static const cli_flag_spec k_floor_flags[] = {
    {"--gamma-floor", CLI_NUMBER, "F", "Γ is clamped to at least F", NULL, NULL},
    {"--fail-below-floor", CLI_SWITCH, NULL, "fail (exit 2, nothing written) where F would clamp",
     NULL, NULL},
    CLI_FLAGS_END};

static const cli_flag_spec k_apply_flags[] = {CLI_FLAGS_INCLUDE(k_haze_flags),
                                              CLI_FLAGS_INCLUDE(k_common_flags), CLI_FLAGS_END};
static const cli_flag_spec k_remove_flags[] = {CLI_FLAGS_INCLUDE(k_haze_flags),
                                               CLI_FLAGS_INCLUDE(k_common_flags),
                                               CLI_FLAGS_INCLUDE(k_floor_flags), CLI_FLAGS_END};
static const cli_flag_spec k_transfer_flags[] = {
    {"--depth", CLI_TEXT, "DEPTH.exr", "depth map, metres (0 or +inf: no geometry)", NULL, NULL},
    {"--from-turbidity", CLI_NUMBER, "T1", "turbidity IMAGE was seen through", NULL, NULL},
    {"--to-turbidity", CLI_NUMBER, "T2", "turbidity to render it for", NULL, NULL},
    {"--from-airlight", CLI_TEXT, "R,G,B", "airlight of IMAGE, linear RGB", NULL, NULL},
    {"--to-airlight", CLI_TEXT, "R,G,B", "airlight to render it with, linear RGB", NULL, NULL},
    CLI_FLAGS_INCLUDE(cli_atmosphere_flags),
    CLI_FLAGS_INCLUDE(cli_camera_flags),
    CLI_FLAGS_INCLUDE(k_common_flags),
    CLI_FLAGS_INCLUDE(k_floor_flags),
    CLI_FLAGS_END};

#define RENDER_NOTES                                                                          \
  "Depth: EXR, metres (one channel or R of RGB); 0 or +inf = no geometry, left unchanged.\n"  \
  "Airlight: linear RGB (0-1 for 8-bit images). MASK: image whose first channel is 0 where\n" \
  "pixels are left alone. PNG/JPEG are 8-bit sRGB, EXR linear float; OUT by extension.\n"

static const cli_command k_render[3] = {
    {"apply",
     "apply IMAGE --depth DEPTH.exr --turbidity T (--airlight R,G,B | --sky SKYIMAGE) -o OUT\n"
     "       [flags]",
     k_apply_flags,
     "Eq. 16: adds the haze of turbidity T to IMAGE at the depths of DEPTH.\n" RENDER_NOTES,
     render_defaults},
    {"remove",
     "remove IMAGE --depth DEPTH.exr --turbidity T (--airlight R,G,B | --sky SKYIMAGE) -o OUT\n"
     "       [flags]",
     k_remove_flags,
     "Inverse of Eq. 16: removes the haze of turbidity T (Γ clamped to the floor).\n" RENDER_NOTES,
     render_defaults},
    {"transfer",
     "transfer IMAGE --depth DEPTH.exr --from-turbidity T1 --to-turbidity T2\n"
     "       --from-airlight R,G,B --to-airlight R,G,B -o OUT [flags]",
     k_transfer_flags,
     "Eq. 18: re-renders IMAGE, seen through turbidity T1, as if seen through T2\n"
     "(--gamma-floor F: Γ²/Γ¹ at most 1/F).\n" RENDER_NOTES,
     render_defaults}};

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* First channel of a loaded image as a new R32F (depth) or R8 (mask) image. */
static aerial_status first_channel(const aerial_image_view* in, int32_t format,
                                   aerial_image** out_image, aerial_image_view* out) {
  int x, y, bpp = aerial_pixel_format_bytes(in->format);
  aerial_status s;
  if (format == AERIAL_PIXEL_FORMAT_R32F && in->format == AERIAL_PIXEL_FORMAT_R32F) {
    *out = *in;
    return AERIAL_OK;
  }
  s = cli_image_create(in->width, in->height, format, AERIAL_TRANSFER_FUNCTION_LINEAR, out_image,
                       out);
  if (s != AERIAL_OK) return s;
  for (y = 0; y < in->height; ++y) {
    const unsigned char* row = (const unsigned char*)in->data + in->stride_bytes * y;
    unsigned char* orow = (unsigned char*)out->data + out->stride_bytes * y;
    for (x = 0; x < in->width; ++x) {
      const unsigned char* px = row + (size_t)x * (size_t)bpp;
      int is_float = in->format == AERIAL_PIXEL_FORMAT_RGB32F ||
                     in->format == AERIAL_PIXEL_FORMAT_RGBA32F ||
                     in->format == AERIAL_PIXEL_FORMAT_R32F;
      if (format == AERIAL_PIXEL_FORMAT_R32F) {
        float v = 0.0f;
        if (is_float)
          memcpy(&v, px, sizeof v);
        else
          v = (float)px[0];
        memcpy(orow + 4 * (size_t)x, &v, sizeof v);
      } else {
        float v = 0.0f;
        if (is_float)
          memcpy(&v, px, sizeof v);
        else
          v = (float)px[in->format == AERIAL_PIXEL_FORMAT_BGR8 ? 2 : 0];
        orow[x] = v != 0.0f ? 255 : 0;
      }
    }
  }
  return AERIAL_OK;
}

static int parse_rgb(const char* cmd, int argc, char** argv, const char* flag, double rgb[3]) {
  const char* text = cli_flag(argc, argv, flag);
  int n = 0, rc;
  if (!text) return cli_usage_error(cmd, "%s R,G,B is required (linear airlight)", flag);
  if ((rc = cli_double_list(cmd, flag, text, rgb, 3, &n))) return rc;
  if (n != 3) return cli_usage_error(cmd, "%s = '%s': expected three values R,G,B", flag, text);
  return 0;
}

static int run(enum render_kind kind, int argc, char** argv) {
  const char* cmd = kind == RENDER_APPLY ? "apply" : kind == RENDER_REMOVE ? "remove" : "transfer";
  aerial_atmosphere atm, atm_to;
  aerial_render_options opt;
  aerial_render_report rep;
  aerial_context* ctx = NULL;
  aerial_camera_profile* profile = NULL;
  aerial_context_options copt;
  aerial_image_save_options save;
  aerial_image_view img, depth_file, depth, mask_file, mask, out;
  aerial_image *img_image = NULL, *depth_file_image = NULL, *depth_image = NULL;
  aerial_image *mask_file_image = NULL, *mask_image = NULL, *out_image = NULL;
  const char *path, *depth_path, *mask_path, *out_path, *sky_path;
  const cli_command* spec = &k_render[kind];
  int rc = 0, threads;
  double t0, seconds, floor, image_seconds, depth_seconds, save_seconds;
  aerial_status s;

  memset(&img, 0, sizeof img);
  memset(&depth_file, 0, sizeof depth_file);
  memset(&depth, 0, sizeof depth);
  memset(&mask_file, 0, sizeof mask_file);
  memset(&mask, 0, sizeof mask);
  memset(&out, 0, sizeof out);
  if ((rc = cli_begin(spec, argc, argv)) != CLI_CONTINUE) return rc;
  path = cli_positional(argc, argv, spec);
  depth_path = cli_flag(argc, argv, "--depth");
  out_path = cli_flag(argc, argv, "-o");
  mask_path = cli_flag(argc, argv, "--mask");
  sky_path = kind == RENDER_TRANSFER ? NULL : cli_flag(argc, argv, "--sky");
  if (!path) return cli_usage_error(cmd, "IMAGE is required (see 'aerial %s --help')", cmd);
  if (!depth_path) return cli_usage_error(cmd, "--depth DEPTH.exr is required");
  if (!out_path) return cli_usage_error(cmd, "-o OUT is required");

  aerial_render_options_defaults(&opt);
  aerial_render_report_defaults(&rep);
  if (kind == RENDER_TRANSFER) {
    if ((rc = cli_parse_atmosphere(cmd, argc, argv, 0, &atm))) return rc;
    atm_to = atm;
    if ((rc = cli_double(cmd, argc, argv, "--from-turbidity", 1, &atm.turbidity))) return rc;
    if ((rc = cli_double(cmd, argc, argv, "--to-turbidity", 1, &atm_to.turbidity))) return rc;
    if ((rc = parse_rgb(cmd, argc, argv, "--from-airlight", opt.airlight_rgb))) return rc;
    if ((rc = parse_rgb(cmd, argc, argv, "--to-airlight", opt.target_airlight_rgb))) return rc;
  } else {
    if ((rc = cli_double(cmd, argc, argv, "--turbidity", 1, &atm.turbidity))) return rc;
    if ((rc = cli_parse_atmosphere(cmd, argc, argv, 1, &atm))) return rc;
    if (sky_path && cli_has(argc, argv, "--airlight"))
      return cli_usage_error(cmd, "give --airlight or --sky, not both");
    if (!sky_path && (rc = parse_rgb(cmd, argc, argv, "--airlight", opt.airlight_rgb))) return rc;
  }
  threads = (int)cli_default_number("--threads");
  if ((rc = cli_int(cmd, argc, argv, "--threads", 0, &threads))) return rc;
  if (threads < 0)
    return cli_usage_error(cmd, "--threads = %d: expected ≥ 0 (0 = all cores)", threads);
  if ((rc = cli_parse_image_save(cmd, argc, argv, &save))) return rc;
  save.thread_count = threads;
  floor = opt.remove_gamma_floor; /* the library's default */
  if (kind != RENDER_APPLY) {
    if ((rc = cli_double(cmd, argc, argv, "--gamma-floor", 0, &floor))) return rc;
    opt.remove_fail_below_floor = cli_has(argc, argv, "--fail-below-floor") ? 1 : 0;
  }
  opt.remove_gamma_floor = floor;
  opt.exact = cli_has(argc, argv, "--exact") ? 1 : 0;

  aerial_context_options_defaults(&copt);
  copt.thread_count = threads;
  if ((s = aerial_context_create(&copt, &ctx)) != AERIAL_OK) return cli_status_error(cmd, s);
  /* --camera FILE: the profile's sensitivity, and its geometry for --sky */
  if ((rc = cli_load_camera(cmd, argc, argv, ctx, &profile))) goto done;

  /* through the context: its pixel limit and its threads (EXR and PNG decoding) */
  t0 = now_s();
  if ((s = cli_image_load(ctx, path, &img_image, &img)) != AERIAL_OK) goto status_error;
  image_seconds = now_s() - t0;
  t0 = now_s();
  if ((s = cli_image_load(ctx, depth_path, &depth_file_image, &depth_file)) != AERIAL_OK)
    goto status_error;
  depth_seconds = now_s() - t0;
  if (depth_file.format != AERIAL_PIXEL_FORMAT_R32F &&
      depth_file.format != AERIAL_PIXEL_FORMAT_RGB32F &&
      depth_file.format != AERIAL_PIXEL_FORMAT_RGBA32F) {
    rc = cli_usage_error(cmd, "--depth %s: expected a float EXR depth map in metres", depth_path);
    goto done;
  }
  if ((s = first_channel(&depth_file, AERIAL_PIXEL_FORMAT_R32F, &depth_image, &depth)) != AERIAL_OK)
    goto status_error;
  if (mask_path) {
    if ((s = cli_image_load(ctx, mask_path, &mask_file_image, &mask_file)) != AERIAL_OK)
      goto status_error;
    if ((s = first_channel(&mask_file, AERIAL_PIXEL_FORMAT_R8, &mask_image, &mask)) != AERIAL_OK)
      goto status_error;
    opt.mask = &mask;
  }
  if (sky_path) {
    aerial_image_view sky;
    aerial_image* sky_image = NULL;
    aerial_projection proj;
    double band_deg = cli_default_number("--sky-band-deg");
    memset(&sky, 0, sizeof sky);
    if ((rc = cli_double(cmd, argc, argv, "--sky-band-deg", 0, &band_deg))) goto done;
    if ((s = cli_image_load(ctx, sky_path, &sky_image, &sky)) != AERIAL_OK) goto status_error;
    if ((rc = cli_parse_frame_projection(cmd, argc, argv, sky.width, sky.height, profile, &proj))) {
      aerial_image_destroy(sky_image);
      goto done;
    }
    s = aerial_airlight_estimate(&sky, &proj, band_deg * PI / 180.0, 95.0, opt.airlight_rgb);
    aerial_image_destroy(sky_image);
    if (s != AERIAL_OK) goto status_error;
  }

  if ((s = cli_image_create(img.width, img.height, img.format, img.transfer, &out_image, &out)) !=
      AERIAL_OK)
    goto status_error;
  t0 = now_s();
  if (kind == RENDER_APPLY)
    s = aerial_render_apply(ctx, &atm, &img, &depth, &out, &opt, &rep);
  else if (kind == RENDER_REMOVE)
    s = aerial_render_remove(ctx, &atm, &img, &depth, &out, &opt, &rep);
  else
    s = aerial_render_transfer(ctx, &atm, &atm_to, &img, &depth, &out, &opt, &rep);
  seconds = now_s() - t0;
  if (s != AERIAL_OK) goto status_error;
  if (kind != RENDER_APPLY && rep.pixels_overflowed > 0) /* before the save clears the message */
    fprintf(stderr, "%s: warning: %s\n", cmd, aerial_last_error());
  t0 = now_s();
  if ((s = aerial_image_save(out_path, &out, &save)) != AERIAL_OK) goto status_error;
  save_seconds = now_s() - t0;

  if (cli_has(argc, argv, "--json")) {
    cli_json j = {0, {0}};
    json_begin_object(&j, NULL);
    json_string(&j, "file", out_path);
    json_int(&j, "pixels_processed", (long long)rep.pixels_processed);
    json_int(&j, "pixels_skipped", (long long)rep.pixels_skipped);
    json_number(&j, "seconds", seconds);
    json_number(&j, "image_load_seconds", image_seconds);
    json_number(&j, "depth_load_seconds", depth_seconds);
    json_number(&j, "save_seconds", save_seconds);
    json_number(&j, "skip_distance_m", rep.skip_distance_m);
    if (kind != RENDER_APPLY) json_int(&j, "pixels_below_floor", (long long)rep.pixels_below_floor);
    if (kind != RENDER_APPLY) json_int(&j, "pixels_overflowed", (long long)rep.pixels_overflowed);
    json_numbers(&j, "airlight_rgb", opt.airlight_rgb, 3);
    json_end_object(&j);
    json_finish(&j);
  } else {
    printf(
        "%s: wrote %s (%dx%d), %lld pixels processed, %lld skipped (nearer than %.2f m, no "
        "geometry or masked), %.4f s\n",
        cmd, out_path, img.width, img.height, (long long)rep.pixels_processed,
        (long long)rep.pixels_skipped, rep.skip_distance_m, seconds);
    if (kind != RENDER_APPLY && rep.pixels_below_floor > 0)
      printf("%s: %lld pixels were beyond the Γ floor %g and clamped\n", cmd,
             (long long)rep.pixels_below_floor, opt.remove_gamma_floor);
  }
  goto done;

status_error:
  rc = cli_status_error(cmd, s);
done:
  aerial_image_destroy(img_image);
  aerial_image_destroy(depth_image); /* NULL when depth is depth_file's view */
  aerial_image_destroy(depth_file_image);
  aerial_image_destroy(mask_image);
  aerial_image_destroy(mask_file_image);
  aerial_image_destroy(out_image);
  aerial_camera_profile_destroy(profile);
  aerial_context_destroy(ctx);
  return rc;
}

int cmd_apply(int argc, char** argv) { return run(RENDER_APPLY, argc, argv); }
int cmd_remove(int argc, char** argv) { return run(RENDER_REMOVE, argc, argv); }
int cmd_transfer(int argc, char** argv) { return run(RENDER_TRANSFER, argc, argv); }
