/* aerial sun: solar position (NREL SPA) for a UTC time and place, per docs/cli.md. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "commands.h"

static int sun_defaults(const char* flag, char* buf, size_t cap) {
  aerial_sun_query q;
  aerial_sun_query_defaults(&q);
  if (strcmp(flag, "--elevation-m") == 0) return snprintf(buf, cap, "%g", q.elevation_m) > 0;
  if (strcmp(flag, "--pressure-mbar") == 0) return snprintf(buf, cap, "%g", q.pressure_mbar) > 0;
  if (strcmp(flag, "--temperature-c") == 0) return snprintf(buf, cap, "%g", q.temperature_c) > 0;
  if (strcmp(flag, "--delta-t-s") == 0) return snprintf(buf, cap, "%g", q.delta_t_s) > 0;
  return 0;
}

static const cli_flag_spec k_sun_flags[] = {
    {"--utc", CLI_TEXT, "TIME", "UTC time, ISO 8601 (2013-05-27T15:45:00Z)", NULL, NULL},
    {"--lat", CLI_NUMBER, "DEG", "latitude, north positive", NULL, NULL},
    {"--lon", CLI_NUMBER, "DEG", "longitude, east positive", NULL, NULL},
    {"--elevation-m", CLI_NUMBER, "H", "observer elevation above sea level, metres", NULL, NULL},
    {"--pressure-mbar", CLI_NUMBER, "P", "air pressure for refraction, millibar", NULL, NULL},
    {"--temperature-c", CLI_NUMBER, "C", "air temperature for refraction, °C", NULL, NULL},
    {"--delta-t-s", CLI_NUMBER, "DT", "ΔT = TT − UT, seconds", NULL, NULL},
    CLI_FLAGS_INCLUDE(cli_json_flag),
    CLI_FLAGS_END};

static const cli_command k_sun = {
    "sun", "sun --utc TIME --lat DEG --lon DEG [flags]", k_sun_flags,
    "Solar zenith (without refraction; apparent_zenith_deg with it) and azimuth (clockwise from\n"
    "north) by the NREL SPA.\n",
    sun_defaults};

int cmd_sun(int argc, char** argv) {
  const char* cmd = "sun";
  const double rad_to_deg = 180.0 / 3.14159265358979323846;
  const char* utc;
  aerial_sun_query q;
  aerial_sun_position pos;
  aerial_status s;
  int rc;
  if ((rc = cli_begin(&k_sun, argc, argv)) != CLI_CONTINUE) return rc;
  utc = cli_flag(argc, argv, "--utc");
  aerial_sun_query_defaults(&q);
  if (!utc)
    return cli_usage_error(cmd, "--utc TIME is required (ISO 8601, e.g. 2013-05-27T15:45:00Z)");
  if ((s = aerial_utc_parse(utc, &q.unix_time_s)) != AERIAL_OK) return cli_status_error(cmd, s);
  if ((rc = cli_double(cmd, argc, argv, "--lat", 1, &q.latitude_deg))) return rc;
  if ((rc = cli_double(cmd, argc, argv, "--lon", 1, &q.longitude_deg))) return rc;
  if ((rc = cli_double(cmd, argc, argv, "--elevation-m", 0, &q.elevation_m))) return rc;
  if ((rc = cli_double(cmd, argc, argv, "--pressure-mbar", 0, &q.pressure_mbar))) return rc;
  if ((rc = cli_double(cmd, argc, argv, "--temperature-c", 0, &q.temperature_c))) return rc;
  if ((rc = cli_double(cmd, argc, argv, "--delta-t-s", 0, &q.delta_t_s))) return rc;
  pos.struct_size = sizeof pos;
  if ((s = aerial_sun_position_compute(&q, &pos)) != AERIAL_OK) return cli_status_error(cmd, s);
  if (cli_has(argc, argv, "--json")) {
    cli_json j = {0, {0}};
    json_begin_object(&j, NULL);
    json_number(&j, "zenith_deg", pos.zenith_rad * rad_to_deg);
    json_number(&j, "azimuth_deg", pos.azimuth_rad * rad_to_deg);
    json_string(&j, "algorithm", "NREL SPA (Reda & Andreas 2008)");
    json_number(&j, "apparent_zenith_deg", pos.apparent_zenith_rad * rad_to_deg);
    json_number(&j, "unix_time_s", q.unix_time_s);
    json_end_object(&j);
    json_finish(&j);
  } else {
    printf("sun zenith %.5f° (apparent %.5f°), azimuth %.5f° (NREL SPA)%s\n",
           pos.zenith_rad * rad_to_deg, pos.apparent_zenith_rad * rad_to_deg,
           pos.azimuth_rad * rad_to_deg,
           pos.zenith_rad * rad_to_deg > 90 ? ", below the horizon" : "");
  }
  return 0;
}
