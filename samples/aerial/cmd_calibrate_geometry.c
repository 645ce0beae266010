/* aerial calibrate-geometry: a fisheye's centre, scale, north and handedness, and the clock's
 * whole-hour offset, from suns seen in frames with their times (aerial_projection_fit_to_sun),
 * per docs/cli.md. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"

#define FIX_CAPACITY 100000
#define LINE_CHARS 4096
/* FIXES.csv: a regular file of at most FIX_CAPACITY lines of LINE_CHARS bytes */
#define FIXES_FILE_BYTES ((long long)FIX_CAPACITY * LINE_CHARS)

static int geo_defaults(const char* flag, char* buf, size_t cap) {
  aerial_sun_fit_options o;
  aerial_sun_fit_options_defaults(&o);
  if (strcmp(flag, "--elevation-m") == 0) return snprintf(buf, cap, "%g", o.elevation_m) > 0;
  if (strcmp(flag, "--max-clock-offset-h") == 0)
    return snprintf(buf, cap, "%d", (int)o.max_clock_offset_h) > 0;
  return 0;
}

static const cli_flag_spec k_geo_flags[] = {
    {"--size", CLI_TEXT, "WxH", "the frames' size in pixels", NULL, NULL},
    {"--lat", CLI_NUMBER, "DEG", "latitude, north positive", NULL, NULL},
    {"--lon", CLI_NUMBER, "DEG", "longitude, east positive", NULL, NULL},
    {"--elevation-m", CLI_NUMBER, "H", "observer elevation above sea level, metres", NULL, NULL},
    {"--max-clock-offset-h", CLI_INTEGER, "N", "search clock offsets of -N..N whole hours, 0–24",
     NULL, NULL},
    CLI_FLAGS_INCLUDE(cli_json_flag),
    CLI_FLAGS_END};

static const cli_command k_geo = {
    "calibrate-geometry", "calibrate-geometry FIXES.csv --size WxH --lat DEG --lon DEG [flags]",
    k_geo_flags,
    "Fits an equidistant fisheye (optical centre, scale, north, mirrored or not) to suns seen in\n"
    "frames. FIXES.csv has the header utc,x,y: each frame's time as its clock gives it (ISO 8601)\n"
    "and the sun's pixel (continuous: a pixel's centre is its index + 0.5). A clock off by whole\n"
    "hours comes out as clock_offset_h (add it to the frames' times). Prints the projection flags\n"
    "for estimate, track, sky and apply.\n",
    geo_defaults};

/* Reads FIXES.csv (utc,x,y) into fixes; returns the count or -1 after printing the error. */
static int read_fixes(const char* cmd, const char* path, aerial_sun_fix* fixes) {
  FILE* f = cli_open_input(cmd, path, FIXES_FILE_BYTES);
  char line[LINE_CHARS];
  int n = 0, row = 0, got;
  if (!f) return -1;
  while ((got = cli_read_line(f, line, sizeof line)) != 0) {
    char utc[64];
    double x, y;
    ++row;
    if (got < 0) {
      if (got == -2)
        fprintf(stderr, "aerial %s: %s:%d: the line holds a NUL byte\n", cmd, path, row);
      else
        fprintf(stderr, "aerial %s: %s:%d: line longer than %d bytes\n", cmd, path, row,
                LINE_CHARS - 1);
      fclose(f);
      return -1;
    }
    if (line[0] == '#' || line[0] == '\0') continue;
    if (row == 1 || (n == 0 && strncmp(line, "utc,", 4) == 0)) {
      if (strncmp(line, "utc,x,y", 7) != 0) {
        fprintf(stderr, "aerial %s: %s:%d: expected the header utc,x,y\n", cmd, path, row);
        fclose(f);
        return -1;
      }
      continue;
    }
    if (n == FIX_CAPACITY) {
      fprintf(stderr, "aerial %s: %s: more than %d fixes\n", cmd, path, FIX_CAPACITY);
      fclose(f);
      return -1;
    }
    if (sscanf(line, "%63[^,],%lf,%lf", utc, &x, &y) != 3 ||
        aerial_utc_parse(utc, &fixes[n].unix_time_s) != AERIAL_OK) {
      fprintf(stderr, "aerial %s: %s:%d: expected TIME,X,Y (%s)\n", cmd, path, row,
              aerial_last_error());
      fclose(f);
      return -1;
    }
    fixes[n].x = x;
    fixes[n].y = y;
    ++n;
  }
  fclose(f);
  return n;
}

int cmd_calibrate_geometry(int argc, char** argv) {
  const char* cmd = "calibrate-geometry";
  const double deg = 180.0 / 3.14159265358979323846;
  const char *size_text, *path;
  aerial_sun_fit_options o;
  aerial_sun_fit_result r;
  aerial_projection p;
  aerial_sun_fix* fixes;
  aerial_status s;
  char flags[512];
  int rc, n, w = 0, h = 0, max_offset;
  if ((rc = cli_begin(&k_geo, argc, argv)) != CLI_CONTINUE) return rc;
  path = cli_positional(argc, argv, &k_geo);
  if (!path) return cli_usage_error(cmd, "FIXES.csv is required (header utc,x,y)");
  size_text = cli_flag(argc, argv, "--size");
  if (!size_text || sscanf(size_text, "%dx%d", &w, &h) != 2)
    return cli_usage_error(cmd, "--size WxH is required (the frames' size in pixels)");
  aerial_sun_fit_options_defaults(&o);
  o.width = w;
  o.height = h;
  if ((rc = cli_double(cmd, argc, argv, "--lat", 1, &o.latitude_deg))) return rc;
  if ((rc = cli_double(cmd, argc, argv, "--lon", 1, &o.longitude_deg))) return rc;
  if ((rc = cli_double(cmd, argc, argv, "--elevation-m", 0, &o.elevation_m))) return rc;
  max_offset = o.max_clock_offset_h;
  if ((rc = cli_int(cmd, argc, argv, "--max-clock-offset-h", 0, &max_offset))) return rc;
  o.max_clock_offset_h = max_offset;
  fixes = (aerial_sun_fix*)malloc(sizeof(aerial_sun_fix) * FIX_CAPACITY);
  if (!fixes) {
    fprintf(stderr, "aerial %s: out of memory\n", cmd);
    return CLI_EXIT_FAILURE;
  }
  n = read_fixes(cmd, path, fixes);
  if (n < 0) {
    free(fixes);
    return CLI_EXIT_FAILURE;
  }
  aerial_projection_defaults(&p);
  aerial_sun_fit_result_defaults(&r);
  s = aerial_projection_fit_to_sun(fixes, n, &o, &p, &r);
  free(fixes);
  if (s != AERIAL_OK) return cli_status_error(cmd, s);
  snprintf(flags, sizeof flags,
           "--projection %s --fov-deg %.4f --north-deg %.4f --center-offset-px %.2f,%.2f%s",
           aerial_projection_kind_name(p.kind), p.fov_rad * deg, p.north_rad * deg,
           p.center_offset_px[0], p.center_offset_px[1], p.mirrored ? " --mirrored" : "");
  if (cli_has(argc, argv, "--json")) {
    cli_json j = {0, {0}};
    json_begin_object(&j, NULL);
    json_string(&j, "projection", aerial_projection_kind_name(p.kind));
    json_number(&j, "fov_deg", p.fov_rad * deg);
    json_number(&j, "north_deg", p.north_rad * deg);
    json_numbers(&j, "center_offset_px", p.center_offset_px, 2);
    json_number(&j, "radius_px", p.radius_px);
    json_bool(&j, "mirrored", p.mirrored != 0);
    json_number(&j, "pixels_per_deg", r.pixels_per_rad / deg);
    json_int(&j, "clock_offset_h", r.clock_offset_h);
    json_number(&j, "rms_px", r.rms_px);
    json_number(&j, "rms_deg", r.rms_rad * deg);
    json_int(&j, "fixes", (long long)r.fix_count);
    json_string(&j, "flags", flags);
    json_end_object(&j);
    json_finish(&j);
  } else {
    printf("%s\n", flags);
    printf("%lld suns, RMS %.2f px (%.3f°), %.4f px/deg, clock offset %+d h%s\n",
           (long long)r.fix_count, r.rms_px, r.rms_rad * deg, r.pixels_per_rad / deg,
           (int)r.clock_offset_h,
           r.clock_offset_h != 0 ? " (add it to the frames' times: --utc is UTC)" : "");
  }
  return 0;
}
