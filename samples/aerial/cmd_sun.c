/* aerial sun: solar position (NREL SPA) for a UTC time and place, per docs/cli.md. */
#include <stdio.h>

#include "cli.h"
#include "commands.h"

int cmd_sun(int argc, char** argv) {
  const char* cmd = "sun";
  static const char* const flags[] = {
      "--utc",           "--lat",       "--lon",  "--elevation-m", "--pressure-mbar",
      "--temperature-c", "--delta-t-s", "--json", "--help",        NULL};
  const double rad_to_deg = 180.0 / 3.14159265358979323846;
  const char* utc = cli_flag(argc, argv, "--utc");
  aerial_sun_query q;
  aerial_sun_position pos;
  aerial_status s;
  int rc;
  if (cli_has(argc, argv, "--help")) {
    printf(
        "usage: aerial sun --utc TIME --lat DEG --lon DEG [--elevation-m H] [--pressure-mbar "
        "P=1013.25]\n"
        "       [--temperature-c C=12] [--delta-t-s DT=69] [--json]\n"
        "Solar zenith (without refraction; apparent_zenith_deg with it) and azimuth (clockwise "
        "from\n"
        "north) by the NREL SPA. TIME is ISO 8601 UTC, e.g. 2013-05-27T15:45:00Z.\n");
    return 0;
  }
  if ((rc = cli_check_flags(cmd, argc, argv, flags))) return rc;
  aerial_sun_query_defaults(&q);
  if (!utc)
    return cli_usage_error(cmd, "--utc TIME is required (ISO 8601, e.g. 2013-05-27T15:45:00Z)");
  if ((s = aerial_parse_utc(utc, &q.unix_time_s)) != AERIAL_OK) return cli_status_error(cmd, s);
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
