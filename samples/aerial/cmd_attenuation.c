/* aerial attenuation / visibility / cameras: Γ_c(s), visibility ↔ turbidity, camera list. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "commands.h"

static const cli_flag_spec k_attenuation_flags[] = {
    {"--turbidity", CLI_NUMBER, "T", "turbidity", NULL, NULL},
    CLI_FLAGS_INCLUDE(cli_atmosphere_flags),
    CLI_FLAGS_INCLUDE(cli_camera_flags),
    {"--distance-m", CLI_TEXT, "D1,D2,...", "distances, metres (comma-separated)", NULL, NULL},
    {"--elevation-deg", CLI_NUMBER, "A",
     "elevation of the view ray (a slanted path; 0 = horizontal)", "0", NULL},
    CLI_FLAGS_INCLUDE(cli_json_flag),
    CLI_FLAGS_END};
static const cli_command k_attenuation = {
    "attenuation", "attenuation --turbidity T --distance-m D1,D2,... [flags]", k_attenuation_flags,
    "Γ_c(s) (Eq. 17) per RGB channel of the camera for each distance (metres).\n", NULL};

static const cli_flag_spec k_visibility_flags[] = {
    {"--turbidity", CLI_NUMBER, "T", "turbidity (gives the visibility)", NULL, NULL},
    {"--visibility-km", CLI_NUMBER, "V", "meteorological visibility, km (gives the turbidity)",
     NULL, NULL},
    CLI_FLAGS_INCLUDE(cli_atmosphere_flags),
    CLI_FLAGS_INCLUDE(cli_json_flag),
    CLI_FLAGS_END};
static const cli_command k_visibility = {
    "visibility", "visibility (--turbidity T | --visibility-km V) [flags]", k_visibility_flags,
    "Meteorological visibility (Koschmieder, 550 nm) ↔ turbidity, and McCartney's weather "
    "class.\n",
    NULL};

static const cli_command k_cameras = {
    "cameras", "cameras [flags]", cli_json_flag,
    "Built-in camera spectral sensitivities (use with --camera NAME).\n", NULL};

int cmd_attenuation(int argc, char** argv) {
  const char* cmd = "attenuation";
  aerial_atmosphere atm;
  aerial_context* ctx = NULL;
  double distances[4096], gamma[3 * 4096], beta_r = 0, beta_m = 0, vis = 0, elevation_deg;
  char camera[512];
  int n = 0, rc, i;
  const char* list;
  aerial_status s;
  if ((rc = cli_begin(&k_attenuation, argc, argv)) != CLI_CONTINUE) return rc;
  elevation_deg = cli_default_number("--elevation-deg");
  if ((rc = cli_double(cmd, argc, argv, "--turbidity", 1, &atm.turbidity))) return rc;
  if ((rc = cli_parse_atmosphere(cmd, argc, argv, 1, &atm))) return rc;
  if ((rc = cli_double(cmd, argc, argv, "--elevation-deg", 0, &elevation_deg))) return rc;
  list = cli_flag(argc, argv, "--distance-m");
  if (!list) return cli_usage_error(cmd, "--distance-m is required (comma-separated metres)");
  if ((rc = cli_double_list(cmd, "--distance-m", list, distances, 4096, &n))) return rc;
  if ((s = aerial_context_create(NULL, &ctx)) != AERIAL_OK) return cli_status_error(cmd, s);
  if ((rc = cli_apply_camera(cmd, argc, argv, ctx))) goto done;
  s = aerial_attenuation_compute(ctx, &atm, elevation_deg * 3.14159265358979323846 / 180.0,
                                 distances, n, gamma);
  if (s == AERIAL_OK) s = aerial_atmosphere_scattering_coefficients(&atm, 550.0, &beta_r, &beta_m);
  if (s == AERIAL_OK) s = aerial_visibility_from_turbidity(&atm, &vis);
  if (s == AERIAL_OK) s = aerial_context_camera_name(ctx, camera, (int32_t)sizeof camera);
  if (s != AERIAL_OK) {
    rc = cli_status_error(cmd, s);
    goto done;
  }
  if (cli_has(argc, argv, "--json")) {
    cli_json j = {0, {0}};
    json_begin_object(&j, NULL);
    json_string(&j, "model", aerial_scattering_model_name(atm.scattering_model));
    json_number(&j, "turbidity", atm.turbidity);
    json_number(&j, "height_m", atm.observer_height_m);
    json_string(&j, "camera", camera);
    json_numbers(&j, "distance_m", distances, n);
    json_begin_array(&j, "gamma_rgb");
    for (i = 0; i < n; ++i) json_numbers(&j, NULL, gamma + 3 * i, 3);
    json_end_array(&j);
    json_number(&j, "beta_rayleigh_550nm_per_m", beta_r);
    json_number(&j, "beta_mie_550nm_per_m", beta_m);
    json_number(&j, "visibility_km", vis / 1000.0);
    json_end_object(&j);
    json_finish(&j);
  } else {
    printf("model %s, T = %g, h0 = %g m, camera %s, visibility %.3f km\n",
           aerial_scattering_model_name(atm.scattering_model), atm.turbidity, atm.observer_height_m,
           camera, vis / 1000.0);
    printf("%14s %10s %10s %10s\n", "distance_m", "gamma_r", "gamma_g", "gamma_b");
    for (i = 0; i < n; ++i)
      printf("%14.1f %10.6f %10.6f %10.6f\n", distances[i], gamma[3 * i], gamma[3 * i + 1],
             gamma[3 * i + 2]);
  }
done:
  aerial_context_destroy(ctx);
  return rc;
}

int cmd_visibility(int argc, char** argv) {
  const char* cmd = "visibility";
  aerial_atmosphere atm;
  double vis_km = 0, vis_m = 0;
  int32_t wc = 0;
  int rc, have_t, have_v;
  aerial_status s;
  if ((rc = cli_begin(&k_visibility, argc, argv)) != CLI_CONTINUE) return rc;
  if ((rc = cli_parse_atmosphere(cmd, argc, argv, 1, &atm))) return rc;
  have_t = cli_has(argc, argv, "--turbidity");
  have_v = cli_has(argc, argv, "--visibility-km");
  if (have_t == have_v)
    return cli_usage_error(cmd, "give exactly one of --turbidity or --visibility-km");
  if (have_v) {
    double t = 0;
    if ((rc = cli_double(cmd, argc, argv, "--visibility-km", 1, &vis_km))) return rc;
    s = aerial_turbidity_from_visibility(&atm, vis_km * 1000.0, &t);
    if (s != AERIAL_OK) return cli_status_error(cmd, s);
    atm.turbidity = t;
  }
  if ((s = aerial_visibility_from_turbidity(&atm, &vis_m)) != AERIAL_OK)
    return cli_status_error(cmd, s);
  if ((s = aerial_atmosphere_weather_class(&atm, &wc)) != AERIAL_OK)
    return cli_status_error(cmd, s);
  if (cli_has(argc, argv, "--json")) {
    cli_json j = {0, {0}};
    json_begin_object(&j, NULL);
    json_number(&j, "turbidity", atm.turbidity);
    json_number(&j, "visibility_km", vis_m / 1000.0);
    json_string(&j, "weather", aerial_weather_class_name(wc));
    json_end_object(&j);
    json_finish(&j);
  } else {
    printf("T = %.4f, visibility %.3f km, %s\n", atm.turbidity, vis_m / 1000.0,
           aerial_weather_class_name(wc));
  }
  return 0;
}

int cmd_cameras(int argc, char** argv) {
  int64_t n = 0, i;
  aerial_status s;
  int json, rc;
  cli_json j = {0, {0}};
  if ((rc = cli_begin(&k_cameras, argc, argv)) != CLI_CONTINUE) return rc;
  json = cli_has(argc, argv, "--json");
  if ((s = aerial_camera_count(&n)) != AERIAL_OK) return cli_status_error("cameras", s);
  if (json) {
    json_begin_object(&j, NULL);
    json_begin_array(&j, "cameras");
  }
  for (i = 0; i < n; ++i) {
    aerial_camera_info info;
    info.struct_size = (uint32_t)sizeof info;
    if ((s = aerial_camera_describe(i, &info)) != AERIAL_OK) return cli_status_error("cameras", s);
    if (json) {
      double range[2];
      range[0] = info.wavelength_min_nm;
      range[1] = info.wavelength_max_nm;
      json_begin_object(&j, NULL);
      json_string(&j, "name", info.name);
      json_numbers(&j, "wavelength_range_nm", range, 2);
      json_string(&j, "source", info.source);
      json_end_object(&j);
    } else {
      printf("%-22s %4.0f-%4.0f nm  %s\n", info.name, info.wavelength_min_nm,
             info.wavelength_max_nm, info.source);
    }
  }
  if (json) {
    json_end_array(&j);
    json_end_object(&j);
    json_finish(&j);
  }
  return 0;
}
