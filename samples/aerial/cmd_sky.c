/* aerial sky: render a Preetham or Hosek–Wilkie sky into a projection (linear EXR or sRGB
 * PNG/JPEG), per docs/cli.md. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"

static int ends_with(const char* s, const char* suffix) {
  size_t n = strlen(s), m = strlen(suffix), i;
  if (m > n) return 0;
  for (i = 0; i < m; ++i) {
    char a = s[n - m + i], b = suffix[i];
    if (a >= 'A' && a <= 'Z') a = (char)(a - 'A' + 'a');
    if (a != b) return 0;
  }
  return 1;
}

static int sky_defaults(const char* flag, char* buf, size_t cap) {
  aerial_sky_render_desc d;
  aerial_sky_render_desc_defaults(&d);
  if (strcmp(flag, "--exposure") == 0) return snprintf(buf, cap, "%g", d.exposure) > 0;
  if (strcmp(flag, "--sky-model") == 0)
    return snprintf(buf, cap, "%s", aerial_sky_model_name(d.sky_model)) > 0;
  if (strcmp(flag, "--ground-albedo") == 0) return snprintf(buf, cap, "%g", d.ground_albedo) > 0;
  return 0;
}

static const cli_flag_spec k_sky_flags[] = {
    {"--turbidity", CLI_NUMBER, "T", "turbidity of the sky", NULL, NULL},
    {"--sun-zenith-deg", CLI_NUMBER, "Z", "sun zenith angle", NULL, NULL},
    {"--sun-azimuth-deg", CLI_NUMBER, "A", "sun azimuth, clockwise from north", NULL, NULL},
    CLI_FLAGS_INCLUDE(cli_projection_flags),
    {"--size", CLI_TEXT, "W[xH]", "image size in pixels (W alone: square)", NULL, NULL},
    {"--exposure", CLI_NUMBER, "E", "linear RGB = E · XYZ (kcd/m²)", NULL, NULL},
    CLI_FLAGS_INCLUDE(cli_sky_model_flags),
    {"-o", CLI_TEXT, "FILE", "output image (.exr linear, .png/.jpg sRGB)", NULL, NULL},
    CLI_FLAGS_INCLUDE(cli_image_save_flags),
    CLI_FLAGS_INCLUDE(cli_json_flag),
    CLI_FLAGS_END};

static const cli_command k_sky = {
    "sky", "sky --turbidity T --sun-zenith-deg Z --sun-azimuth-deg A --size W[xH] -o FILE [flags]",
    k_sky_flags,
    "Preetham sky (Eq. 6; the default) or Hosek–Wilkie 2012 (T 1–10, ground albedo 0–1, used\n"
    "by hosek-wilkie only); EXR is linear float, PNG/JPEG sRGB 8-bit. Below the horizon is "
    "black.\n",
    sky_defaults};

int cmd_sky(int argc, char** argv) {
  const char* cmd = "sky";
  const double deg_to_rad = 3.14159265358979323846 / 180.0;
  const char* size;
  const char* out;
  aerial_sky_render_desc d;
  aerial_projection proj;
  aerial_image* owner = NULL;
  aerial_image_view img;
  aerial_image_save_options save;
  aerial_status s;
  double z = 0, a = 0, lmax = 0;
  int rc, w = 0, h = 0, is_exr;
  char* end;
  if ((rc = cli_begin(&k_sky, argc, argv)) != CLI_CONTINUE) return rc;
  size = cli_flag(argc, argv, "--size");
  out = cli_flag(argc, argv, "-o");
  aerial_sky_render_desc_defaults(&d);
  if ((rc = cli_double(cmd, argc, argv, "--turbidity", 1, &d.turbidity))) return rc;
  if ((rc = cli_double(cmd, argc, argv, "--sun-zenith-deg", 1, &z))) return rc;
  if ((rc = cli_double(cmd, argc, argv, "--sun-azimuth-deg", 1, &a))) return rc;
  if ((rc = cli_double(cmd, argc, argv, "--exposure", 0, &d.exposure))) return rc;
  if ((rc = cli_parse_sky_model(cmd, argc, argv, &d.sky_model, &d.ground_albedo))) return rc;
  if ((rc = cli_parse_image_save(cmd, argc, argv, &save))) return rc;
  d.sun.zenith_rad = z * deg_to_rad;
  d.sun.azimuth_rad = a * deg_to_rad;
  if (!size) return cli_usage_error(cmd, "--size W[xH] is required");
  {
    /* parsed as long long and range-checked before narrowing: 4294967306 is not 10 */
    long long wl = strtoll(size, &end, 10), hl;
    if (end == size) return cli_usage_error(cmd, "--size '%.64s': expected W or WxH", size);
    if (*end == 'x' || *end == 'X') {
      const char* hs = end + 1;
      hl = strtoll(hs, &end, 10);
      if (end == hs) return cli_usage_error(cmd, "--size '%.64s': expected W or WxH", size);
    } else {
      hl = wl;
    }
    if (*end != '\0' || wl < 1 || hl < 1 || wl > 65536 || hl > 65536)
      return cli_usage_error(cmd, "--size '%.64s': expected W or WxH with 1..65536 pixels", size);
    w = (int)wl;
    h = (int)hl;
  }
  if (!out) return cli_usage_error(cmd, "-o FILE is required (.exr, .png or .jpg)");
  is_exr = ends_with(out, ".exr");
  if (!is_exr && !ends_with(out, ".png") && !ends_with(out, ".jpg") && !ends_with(out, ".jpeg"))
    return cli_usage_error(cmd, "-o %s: expected a .exr, .png or .jpg file", out);
  if ((rc = cli_parse_projection(cmd, argc, argv, w, h, &proj))) return rc;
  d.projection = &proj;
  s = cli_image_create(w, h, is_exr ? AERIAL_PIXEL_FORMAT_RGB32F : AERIAL_PIXEL_FORMAT_RGB8,
                       is_exr ? AERIAL_TRANSFER_FUNCTION_LINEAR : AERIAL_TRANSFER_FUNCTION_SRGB,
                       &owner, &img);
  if (s != AERIAL_OK) return cli_status_error(cmd, s);
  if ((s = aerial_sky_render(&d, &img, &lmax)) != AERIAL_OK ||
      (s = aerial_image_save(out, &img, &save)) != AERIAL_OK) {
    rc = cli_status_error(cmd, s);
    aerial_image_destroy(owner);
    return rc;
  }
  aerial_image_destroy(owner);
  if (cli_has(argc, argv, "--json")) {
    cli_json j = {0, {0}};
    json_begin_object(&j, NULL);
    json_string(&j, "file", out);
    json_number(&j, "luminance_max", lmax);
    json_string(&j, "sky_model", aerial_sky_model_name(d.sky_model));
    json_number(&j, "ground_albedo", d.ground_albedo);
    json_end_object(&j);
    json_finish(&j);
  } else {
    printf("wrote %s (%dx%d, %s, %s sky", out, w, h, aerial_projection_kind_name(proj.kind),
           cli_sky_model_title(d.sky_model));
    if (d.sky_model == AERIAL_SKY_MODEL_HOSEK_WILKIE) printf(", ground albedo %g", d.ground_albedo);
    printf("), peak luminance %.0f cd/m²\n", lmax);
  }
  return 0;
}
