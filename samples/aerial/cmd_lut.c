/* aerial lut: fill an attenuation texture and write it as EXR. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"

static const double k_pi = 3.14159265358979323846;

static int lut_defaults(const char* flag, char* buf, size_t cap) {
  aerial_lut_desc d;
  aerial_lut_desc_defaults(&d);
  if (strcmp(flag, "--height") == 0) return snprintf(buf, cap, "%d", (int)d.height) > 0;
  if (strcmp(flag, "--turbidity-min") == 0) return snprintf(buf, cap, "%g", d.turbidity_min) > 0;
  if (strcmp(flag, "--turbidity-max") == 0) return snprintf(buf, cap, "%g", d.turbidity_max) > 0;
  return 0;
}

static const cli_flag_spec k_lut_flags[] = {
    {"--turbidity", CLI_NUMBER, "T", "turbidity (not for distance-turbidity)", NULL, NULL},
    CLI_FLAGS_INCLUDE(cli_atmosphere_flags),
    CLI_FLAGS_INCLUDE(cli_camera_flags),
    {"--layout", CLI_TEXT, "L", "texture layout: distance, distance-turbidity, distance-elevation",
     NULL, NULL},
    {"--width", CLI_INTEGER, "W", "texels along distance", NULL, NULL},
    {"--height", CLI_INTEGER, "H", "rows (turbidities or elevations; 1 for distance)", NULL, NULL},
    {"--max-distance-m", CLI_NUMBER, "D", "distance of the last column, metres", NULL, NULL},
    {"--turbidity-min", CLI_NUMBER, "A", "turbidity of row 0 (distance-turbidity)", NULL, NULL},
    {"--turbidity-max", CLI_NUMBER, "B", "turbidity of the last row (distance-turbidity)", NULL,
     NULL},
    {"--elevation-min-deg", CLI_NUMBER, "E0", "elevation of row 0 (distance-elevation)", "0", NULL},
    {"--elevation-max-deg", CLI_NUMBER, "E1", "elevation of the last row (distance-elevation)",
     "90", NULL},
    {"--half", CLI_SWITCH, NULL, "half-float texels (RGBA16F; default RGBA32F)", NULL, NULL},
    {"--bottom-up", CLI_SWITCH, NULL, "scanline 0 = the last row (three.js EXRLoader)", NULL, NULL},
    {"-o", CLI_TEXT, "FILE.exr", "output file", NULL, NULL},
    CLI_FLAGS_INCLUDE(cli_json_flag),
    CLI_FLAGS_END};

static const cli_command k_lut = {
    "lut",
    "lut --layout distance|distance-turbidity|distance-elevation --width W --max-distance-m D\n"
    "       [--turbidity T] -o FILE.exr [flags]",
    k_lut_flags,
    "Texel mapping: s = max_distance_m·(i/(W−1))³ (u = cbrt(s/s_max)); rows: see aerial.h, "
    "aerial_lut_fill.\n"
    "Rows: scanline 0 is row 0 (T_min or elevation min: top-down, the default); --bottom-up\n"
    "writes scanline 0 = row H−1 for loaders that put scanline 0 at the bottom (three.js\n"
    "EXRLoader). The EXR header carries all of this (aerial.* attributes; --json prints them).\n"
    "Shaders reproduce it with aerial_lut_uv() (bindings/shaders).\n",
    lut_defaults};

int cmd_lut(int argc, char** argv) {
  const char* cmd = "lut";
  aerial_atmosphere atm;
  aerial_lut_desc desc;
  aerial_context* ctx = NULL;
  const char* layout;
  const char* out;
  double emin, emax;
  uint64_t bytes = 0;
  void* texels = NULL;
  int rc = 0;
  aerial_status s;
  const char* mapping;
  char row_order[160];
  if ((rc = cli_begin(&k_lut, argc, argv)) != CLI_CONTINUE) return rc;
  layout = cli_flag(argc, argv, "--layout");
  out = cli_flag(argc, argv, "-o");
  emin = cli_default_number("--elevation-min-deg");
  emax = cli_default_number("--elevation-max-deg");
  if ((rc = cli_parse_atmosphere(cmd, argc, argv, 1, &atm))) return rc;
  aerial_lut_desc_defaults(&desc);
  if (!layout)
    return cli_usage_error(
        cmd, "--layout is required (distance, distance-turbidity or distance-elevation)");
  if ((s = aerial_lut_layout_from_name(layout, &desc.layout)) != AERIAL_OK)
    return cli_status_error(cmd, s);
  if (desc.layout != AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY && !cli_has(argc, argv, "--turbidity"))
    return cli_usage_error(cmd, "--turbidity is required for layout %s", layout);
  if ((rc = cli_int(cmd, argc, argv, "--width", 1, &desc.width))) return rc;
  if ((rc = cli_int(cmd, argc, argv, "--height", 0, &desc.height))) return rc;
  if ((rc = cli_double(cmd, argc, argv, "--max-distance-m", 1, &desc.max_distance_m))) return rc;
  if ((rc = cli_double(cmd, argc, argv, "--turbidity-min", 0, &desc.turbidity_min))) return rc;
  if ((rc = cli_double(cmd, argc, argv, "--turbidity-max", 0, &desc.turbidity_max))) return rc;
  if ((rc = cli_double(cmd, argc, argv, "--elevation-min-deg", 0, &emin))) return rc;
  if ((rc = cli_double(cmd, argc, argv, "--elevation-max-deg", 0, &emax))) return rc;
  desc.elevation_min_rad = emin * k_pi / 180.0;
  desc.elevation_max_rad = emax * k_pi / 180.0;
  desc.texel_format =
      cli_has(argc, argv, "--half") ? AERIAL_TEXEL_FORMAT_RGBA16F : AERIAL_TEXEL_FORMAT_RGBA32F;
  desc.row_order = cli_has(argc, argv, "--bottom-up") ? AERIAL_LUT_ROW_ORDER_BOTTOM_UP
                                                      : AERIAL_LUT_ROW_ORDER_TOP_DOWN;
  if (desc.layout == AERIAL_LUT_LAYOUT_DISTANCE) desc.height = 1;
  if (!out) return cli_usage_error(cmd, "-o FILE.exr is required");
  if ((s = aerial_lut_size_bytes(&desc, &bytes)) != AERIAL_OK) return cli_status_error(cmd, s);
  if ((s = aerial_context_create(NULL, &ctx)) != AERIAL_OK) return cli_status_error(cmd, s);
  if ((rc = cli_apply_camera(cmd, argc, argv, ctx))) goto done;
  texels = malloc((size_t)bytes);
  if (!texels) {
    fprintf(stderr, "aerial lut: out of memory (%llu bytes)\n", (unsigned long long)bytes);
    rc = CLI_EXIT_FAILURE;
    goto done;
  }
  s = aerial_lut_fill(ctx, &atm, &desc, texels, bytes);
  if (s == AERIAL_OK) s = aerial_lut_write_exr(&desc, texels, out);
  if (s != AERIAL_OK) {
    rc = cli_status_error(cmd, s);
    goto done;
  }
  /* The same strings as the EXR's "aerial.mapping" and "aerial.rowOrder" attributes
   * (core/render/lut.cpp; tests/cli/lut_exr_test.sh compares them with the file's header). */
  mapping = desc.layout == AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY
                ? "cbrt-distance/log-turbidity: u=cbrt(s/s_max) (column i: s=s_max*(i/(W-1))^3); "
                  "v=ln(1+(T-T_min)/eps)/ln(1+(T_max-T_min)/eps), eps=0.25 (row j: v=j/(H-1)); "
                  "texture coords ((u*(W-1)+0.5)/W, (v*(H-1)+0.5)/H)"
            : desc.layout == AERIAL_LUT_LAYOUT_DISTANCE_ELEVATION
                ? "cbrt-distance/sqrt-elevation: u=cbrt(s/s_max) (column i: s=s_max*(i/(W-1))^3); "
                  "v=(w(a)-w(a_min))/(w(a_max)-w(a_min)), w(a)=sign(a)*sqrt(|a|/(pi/2)) (row j: "
                  "v=j/(H-1)); texture coords ((u*(W-1)+0.5)/W, (v*(H-1)+0.5)/H)"
                : "cbrt-distance: u=cbrt(s/s_max) (column i: s=s_max*(i/(W-1))^3)";
  {
    const char* lo =
        desc.layout == AERIAL_LUT_LAYOUT_DISTANCE_ELEVATION ? "elevation min" : "T_min";
    const char* hi =
        desc.layout == AERIAL_LUT_LAYOUT_DISTANCE_ELEVATION ? "elevation max" : "T_max";
    if (desc.layout == AERIAL_LUT_LAYOUT_DISTANCE)
      snprintf(row_order, sizeof row_order, "top-down: one row (scanline 0)");
    else if (desc.row_order == AERIAL_LUT_ROW_ORDER_BOTTOM_UP)
      snprintf(row_order, sizeof row_order,
               "bottom-up: scanline 0 is row H-1 = %s, scanline H-1 is row 0 = %s (for loaders "
               "that put scanline 0 at v=1, e.g. three.js EXRLoader)",
               hi, lo);
    else
      snprintf(row_order, sizeof row_order,
               "top-down: scanline 0 is row 0 = %s, scanline H-1 is row H-1 = %s", lo, hi);
  }
  if (cli_has(argc, argv, "--json")) {
    cli_json j = {0, {0}};
    json_begin_object(&j, NULL);
    json_string(&j, "layout", aerial_lut_layout_name(desc.layout));
    json_int(&j, "width", desc.width);
    json_int(&j, "height", desc.height);
    json_number(&j, "max_distance_m", desc.max_distance_m);
    if (desc.layout == AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY) {
      json_number(&j, "turbidity_min", desc.turbidity_min);
      json_number(&j, "turbidity_max", desc.turbidity_max);
    }
    if (desc.layout == AERIAL_LUT_LAYOUT_DISTANCE_ELEVATION) {
      json_number(&j, "elevation_min_rad", desc.elevation_min_rad);
      json_number(&j, "elevation_max_rad", desc.elevation_max_rad);
    }
    json_begin_object(&j, "mapping");
    json_string(&j, "formula", mapping);
    json_string(&j, "shader_function", "aerial_lut_uv");
    json_end_object(&j);
    json_string(&j, "row_order", row_order);
    json_bool(&j, "bottom_up", desc.row_order == AERIAL_LUT_ROW_ORDER_BOTTOM_UP);
    json_string(&j, "texel_format",
                desc.texel_format == AERIAL_TEXEL_FORMAT_RGBA16F ? "rgba16f" : "rgba32f");
    json_string(&j, "version", aerial_version_string());
    json_string(&j, "file", out);
    json_end_object(&j);
    json_finish(&j);
  } else {
    printf("wrote %s: %s LUT %dx%d (%s), max distance %g m\n%s (shader: aerial_lut_uv)\nrows: %s\n",
           out, aerial_lut_layout_name(desc.layout), desc.width, desc.height,
           desc.texel_format == AERIAL_TEXEL_FORMAT_RGBA16F ? "half" : "float", desc.max_distance_m,
           mapping, row_order);
  }
done:
  free(texels);
  aerial_context_destroy(ctx);
  return rc;
}
