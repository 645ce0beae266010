/* aerial sky-mask: the occluder mask of one camera's sky frames (aerial_sky_mask_compute), written
 * as an 8-bit grey image (255 sky, 0 not), per docs/cli.md. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"

#define SKY_MASK_MAX_FRAMES 512

static int sky_mask_defaults(const char* flag, char* buf, size_t cap) {
  aerial_sky_mask_options o;
  aerial_sky_mask_options_defaults(&o);
  if (strcmp(flag, "--dark-ratio") == 0) return snprintf(buf, cap, "%g", o.dark_ratio) > 0;
  if (strcmp(flag, "--foliage-ratio") == 0) return snprintf(buf, cap, "%g", o.foliage_ratio) > 0;
  if (strcmp(flag, "--blue-ratio") == 0) return snprintf(buf, cap, "%g", o.blue_ratio) > 0;
  if (strcmp(flag, "--min-sky-fraction") == 0)
    return snprintf(buf, cap, "%g", o.min_sky_fraction) > 0;
  if (strcmp(flag, "--margin-px") == 0) return snprintf(buf, cap, "%d", (int)o.margin_px) > 0;
  if (strcmp(flag, "--min-elevation-deg") == 0)
    return snprintf(buf, cap, "%g", o.min_elevation_rad * 180.0 / 3.14159265358979323846) > 0;
  return 0;
}

static const cli_flag_spec k_sky_mask_flags[] = {
    CLI_FLAGS_INCLUDE(cli_projection_flags),
    {"--dark-ratio", CLI_NUMBER, "R", "darker than R × the sky's upper quartile at that zenith",
     NULL, NULL},
    {"--foliage-ratio", CLI_NUMBER, "G", "green above G × max(red, blue): vegetation", NULL, NULL},
    {"--blue-ratio", CLI_NUMBER, "B", "a dark pixel with blue above B × max(red, green) is sky",
     NULL, NULL},
    {"--min-sky-fraction", CLI_NUMBER, "F", "sky where at least F of the frames see sky", NULL,
     NULL},
    {"--margin-px", CLI_INTEGER, "N", "occluders grown by N pixels", NULL, NULL},
    {"--min-elevation-deg", CLI_NUMBER, "E", "below this elevation: not sky", NULL, NULL},
    {"-o", CLI_TEXT, "FILE", "output mask (.png; 255 sky, 0 not sky)", NULL, NULL},
    CLI_FLAGS_INCLUDE(cli_image_save_flags),
    CLI_FLAGS_INCLUDE(cli_json_flag),
    CLI_FLAGS_END};

static const cli_command k_sky_mask = {
    "sky-mask", "sky-mask FRAME [FRAME...] -o MASK.png [flags]", k_sky_mask_flags,
    "Not sky: outside the projection or below E; dark and not blue (trees, buildings, masts,\n"
    "the housing); green (vegetation). Clouds are sky: the fit's RANSAC rejects them. Several\n"
    "frames of one camera (fixed, same geometry) keep a pixel as sky when at least F of them\n"
    "see sky there: static occluders are masked, what passes over the sky is not. The mask is\n"
    "what estimate takes as --mask FILE (--mask auto: the frame's own mask).\n",
    sky_mask_defaults};

int cmd_sky_mask(int argc, char** argv) {
  const char* cmd = "sky-mask";
  const char* paths[SKY_MASK_MAX_FRAMES];
  aerial_image* images[SKY_MASK_MAX_FRAMES];
  aerial_image_view* views = NULL;
  aerial_image* mask_image = NULL;
  aerial_image_view mask;
  aerial_projection proj;
  aerial_sky_mask_options o;
  aerial_image_save_options save;
  aerial_status s;
  const char* out;
  int rc, n, k, loaded = 0, margin;
  double elevation_deg;
  long long sky = 0, y, x;
  if ((rc = cli_begin(&k_sky_mask, argc, argv)) != CLI_CONTINUE) return rc;
  n = cli_positionals(argc, argv, &k_sky_mask, paths, SKY_MASK_MAX_FRAMES);
  if (n < 1) return cli_usage_error(cmd, "at least one FRAME is required");
  if (n > SKY_MASK_MAX_FRAMES)
    return cli_usage_error(cmd, "%d frames: at most %d", n, SKY_MASK_MAX_FRAMES);
  out = cli_flag(argc, argv, "-o");
  if (!out) return cli_usage_error(cmd, "-o MASK.png is required");
  aerial_sky_mask_options_defaults(&o);
  margin = o.margin_px;
  elevation_deg = o.min_elevation_rad * 180.0 / 3.14159265358979323846;
  if ((rc = cli_double(cmd, argc, argv, "--dark-ratio", 0, &o.dark_ratio)) ||
      (rc = cli_double(cmd, argc, argv, "--foliage-ratio", 0, &o.foliage_ratio)) ||
      (rc = cli_double(cmd, argc, argv, "--blue-ratio", 0, &o.blue_ratio)) ||
      (rc = cli_double(cmd, argc, argv, "--min-sky-fraction", 0, &o.min_sky_fraction)) ||
      (rc = cli_int(cmd, argc, argv, "--margin-px", 0, &margin)) ||
      (rc = cli_double(cmd, argc, argv, "--min-elevation-deg", 0, &elevation_deg)) ||
      (rc = cli_parse_image_save(cmd, argc, argv, &save)))
    return rc;
  o.margin_px = margin;
  o.min_elevation_rad = elevation_deg * 3.14159265358979323846 / 180.0;
  views = (aerial_image_view*)calloc((size_t)n, sizeof *views);
  if (!views) {
    fprintf(stderr, "aerial %s: out of memory\n", cmd);
    return CLI_EXIT_FAILURE;
  }
  for (k = 0; k < n; ++k, ++loaded) {
    if ((s = cli_image_load(NULL, paths[k], &images[k], &views[k])) != AERIAL_OK) {
      rc = cli_status_error(cmd, s);
      goto done;
    }
    if (views[k].width != views[0].width || views[k].height != views[0].height) {
      rc = cli_usage_error(cmd, "%s is %dx%d; %s is %dx%d: the frames of one camera share a size",
                           paths[k], (int)views[k].width, (int)views[k].height, paths[0],
                           (int)views[0].width, (int)views[0].height);
      ++loaded;
      goto done;
    }
  }
  if ((rc = cli_parse_projection(cmd, argc, argv, views[0].width, views[0].height, &proj)))
    goto done;
  if ((s = cli_image_create(views[0].width, views[0].height, AERIAL_PIXEL_FORMAT_R8,
                            AERIAL_TRANSFER_FUNCTION_LINEAR, &mask_image, &mask)) != AERIAL_OK ||
      (s = aerial_sky_mask_compute(views, n, &proj, &o, &mask)) != AERIAL_OK ||
      (s = aerial_image_save(out, &mask, &save)) != AERIAL_OK) {
    rc = cli_status_error(cmd, s);
    goto done;
  }
  for (y = 0; y < mask.height; ++y)
    for (x = 0; x < mask.width; ++x)
      sky += ((const unsigned char*)mask.data)[y * mask.stride_bytes + x] != 0;
  if (cli_has(argc, argv, "--json")) {
    cli_json j = {0, {0}};
    json_begin_object(&j, NULL);
    json_string(&j, "file", out);
    json_int(&j, "frames", n);
    json_int(&j, "width", mask.width);
    json_int(&j, "height", mask.height);
    json_int(&j, "sky_pixels", sky);
    json_number(&j, "sky_fraction", (double)sky / ((double)mask.width * (double)mask.height));
    json_end_object(&j);
    json_finish(&j);
  } else {
    printf("wrote %s (%dx%d from %d frame%s): %.1f %% of the frame is sky\n", out, (int)mask.width,
           (int)mask.height, n, n == 1 ? "" : "s",
           100.0 * (double)sky / ((double)mask.width * (double)mask.height));
  }
  rc = 0;
done:
  for (k = 0; k < loaded; ++k) aerial_image_destroy(images[k]);
  aerial_image_destroy(mask_image);
  free(views);
  return rc;
}
