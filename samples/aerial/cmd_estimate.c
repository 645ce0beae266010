/* aerial estimate: turbidity of a sky frame (paper Sect. 3, Eq. 9), per docs/cli.md. */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "commands.h"
#include "estimate_common.h"

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

const char* est_termination_name(int32_t termination) {
  switch (termination) {
    case AERIAL_TERMINATION_CONVERGED:
      return "converged";
    case AERIAL_TERMINATION_NO_CONVERGENCE:
      return "no_convergence";
    default:
      return "failure";
  }
}

const cli_flag_spec est_model_flags[] = {
    CLI_FLAGS_INCLUDE(cli_sky_model_flags),
    {"--circumsolar-deg", CLI_NUMBER, "C", "do not fit samples this close to the sun, 0–45", NULL,
     NULL},
    {"--poor-fit-residual-rms", CLI_NUMBER, "X", "poor fit above this RMS log-luminance residual",
     NULL, NULL},
    {"--poor-fit-inlier-fraction", CLI_NUMBER, "F", "poor fit below this fraction of inliers", NULL,
     NULL},
    {"--response", CLI_TEXT, "auto|held|fit",
     "camera response: fit its exponent with T (auto: for 8-bit frames)", NULL, NULL},
    {"--response-exponent", CLI_NUMBER, "P", "--response held: values ∝ luminance^P, 0.2–3", NULL,
     NULL},
    CLI_FLAGS_END};
const cli_flag_spec est_sun_search_flags[] = {
    {"--sun-search-deg", CLI_NUMBER, "D", "--refine-sun: search the sun this far first, 0–180",
     NULL, NULL},
    {"--poor-fit-sun-moved-deg", CLI_NUMBER, "M", "poor fit when the refined sun moved farther",
     NULL, NULL},
    CLI_FLAGS_END};
const cli_flag_spec est_run_flags[] = {
    {"--runs", CLI_INTEGER, "K", "independent runs (run k uses seed S + k)", "1", NULL},
    {"--seed", CLI_INTEGER, "S", "random seed, a non-negative integer", "1", NULL},
    {"--robust", CLI_TEXT, "auto|off|ransac", "outlier handling", NULL, NULL},
    {"--refine-sun", CLI_SWITCH, NULL, "refine the sun's zenith and azimuth with T", NULL, NULL},
    {"--refine-sun-azimuth", CLI_SWITCH, NULL, "refine only the sun's azimuth (a sun from --utc)",
     NULL, NULL},
    CLI_FLAGS_END};
const cli_flag_spec est_image_flags[] = {
    {"--samples", CLI_INTEGER, "N", "sky samples drawn from the frame", NULL, NULL},
    {"--min-elevation-deg", CLI_NUMBER, "E", "do not sample below this elevation", NULL, NULL},
    {"--sun-exclusion-deg", CLI_NUMBER, "R", "do not sample this close to the sun", NULL, NULL},
    CLI_FLAGS_END};

static const char* response_name(int32_t mode) {
  return mode == AERIAL_RESPONSE_MODE_HELD           ? "held"
         : mode == AERIAL_RESPONSE_MODE_FIT_EXPONENT ? "fit"
                                                     : "auto";
}

static const char* robust_name(int32_t mode) {
  return mode == AERIAL_ROBUST_MODE_OFF      ? "off"
         : mode == AERIAL_ROBUST_MODE_RANSAC ? "ransac"
                                             : "auto";
}

int est_defaults(const char* flag, char* buf, size_t cap) {
  aerial_estimate_options d;
  const double k = 180.0 / EST_PI;
  aerial_estimate_options_defaults(&d);
  if (strcmp(flag, "--sky-model") == 0)
    return snprintf(buf, cap, "%s", aerial_sky_model_name(d.sky_model)) > 0;
  if (strcmp(flag, "--ground-albedo") == 0) return snprintf(buf, cap, "%g", d.ground_albedo) > 0;
  if (strcmp(flag, "--circumsolar-deg") == 0)
    return snprintf(buf, cap, "%g", d.circumsolar_rad * k) > 0;
  if (strcmp(flag, "--poor-fit-residual-rms") == 0)
    return snprintf(buf, cap, "%g", d.poor_fit_residual_rms) > 0;
  if (strcmp(flag, "--poor-fit-inlier-fraction") == 0)
    return snprintf(buf, cap, "%g", d.poor_fit_inlier_fraction) > 0;
  if (strcmp(flag, "--sun-search-deg") == 0)
    return snprintf(buf, cap, "%g", d.sun_search_rad * k) > 0;
  if (strcmp(flag, "--poor-fit-sun-moved-deg") == 0)
    return snprintf(buf, cap, "%g", d.poor_fit_sun_moved_rad * k) > 0;
  if (strcmp(flag, "--response") == 0)
    return snprintf(buf, cap, "%s", response_name(d.response_mode)) > 0;
  if (strcmp(flag, "--response-exponent") == 0)
    return snprintf(buf, cap, "%g", d.response_exponent) > 0;
  if (strcmp(flag, "--samples") == 0) return snprintf(buf, cap, "%d", (int)d.sample_count) > 0;
  if (strcmp(flag, "--robust") == 0)
    return snprintf(buf, cap, "%s", robust_name(d.robust_mode)) > 0;
  if (strcmp(flag, "--min-elevation-deg") == 0)
    return snprintf(buf, cap, "%g", d.min_elevation_rad * k) > 0;
  if (strcmp(flag, "--sun-exclusion-deg") == 0)
    return snprintf(buf, cap, "%g", d.sun_exclusion_rad * k) > 0;
  return 0;
}

int est_parse_options(const char* cmd, int argc, char** argv, int image, aerial_estimate_options* o,
                      int* runs, uint64_t* seed) {
  int rc, n = o->sample_count;
  double deg;
  const char* robust = cli_flag(argc, argv, "--robust");
  const char* seed_text = cli_flag(argc, argv, "--seed");
  if (image) {
    if ((rc = cli_int(cmd, argc, argv, "--samples", 0, &n))) return rc;
    if (n < 1 || n > 1000000) return cli_usage_error(cmd, "--samples %d: expected 1..1000000", n);
    o->sample_count = n;
  }
  *runs = (int)cli_default_number("--runs");
  if ((rc = cli_int(cmd, argc, argv, "--runs", 0, runs))) return rc;
  if (*runs < 1 || *runs > EST_MAX_RUNS)
    return cli_usage_error(cmd, "--runs %d: expected 1..%d", *runs, EST_MAX_RUNS);
  *seed = (uint64_t)cli_default_number("--seed");
  if (seed_text) {
    char* end;
    unsigned long long v = strtoull(seed_text, &end, 10);
    if (end == seed_text || *end != '\0' || seed_text[0] == '-')
      return cli_usage_error(cmd, "--seed '%s': expected a non-negative integer", seed_text);
    *seed = (uint64_t)v;
  } else if (cli_has(argc, argv, "--seed")) {
    return cli_usage_error(cmd, "--seed needs a value");
  }
  if (robust) {
    if (strcmp(robust, "auto") == 0)
      o->robust_mode = AERIAL_ROBUST_MODE_AUTO;
    else if (strcmp(robust, "off") == 0)
      o->robust_mode = AERIAL_ROBUST_MODE_OFF;
    else if (strcmp(robust, "ransac") == 0)
      o->robust_mode = AERIAL_ROBUST_MODE_RANSAC;
    else
      return cli_usage_error(cmd, "--robust '%s': expected auto, off or ransac", robust);
  } else if (cli_has(argc, argv, "--robust")) {
    return cli_usage_error(cmd, "--robust needs a value (auto, off or ransac)");
  }
  if (cli_has(argc, argv, "--refine-sun") && cli_has(argc, argv, "--refine-sun-azimuth"))
    return cli_usage_error(cmd, "--refine-sun and --refine-sun-azimuth: give one of them");
  o->refine_sun = cli_has(argc, argv, "--refine-sun-azimuth") ? AERIAL_REFINE_SUN_AZIMUTH
                  : cli_has(argc, argv, "--refine-sun")       ? AERIAL_REFINE_SUN_FULL
                                                              : AERIAL_REFINE_SUN_OFF;
  if (image) {
    deg = o->min_elevation_rad * 180.0 / EST_PI;
    if ((rc = cli_double(cmd, argc, argv, "--min-elevation-deg", 0, &deg))) return rc;
    o->min_elevation_rad = deg * EST_PI / 180.0;
    deg = o->sun_exclusion_rad * 180.0 / EST_PI;
    if ((rc = cli_double(cmd, argc, argv, "--sun-exclusion-deg", 0, &deg))) return rc;
    o->sun_exclusion_rad = deg * EST_PI / 180.0;
  }
  return est_parse_model_options(cmd, argc, argv, 1, o);
}

/* --NAME in degrees into *rad (untouched when absent), checked against [lo, hi] (lo excluded when
 * open_lo) here so that the message names the flag in degrees; the library checks the same ranges
 * in radians. */
static int parse_deg(const char* cmd, int argc, char** argv, const char* name, double lo,
                     int open_lo, double hi, double* rad) {
  double deg = *rad * 180.0 / EST_PI;
  int rc = cli_double(cmd, argc, argv, name, 0, &deg);
  if (rc) return rc;
  if (cli_flag(argc, argv, name) && (deg < lo || (open_lo && deg == lo) || deg > hi))
    return cli_usage_error(cmd, "%s %g: expected %s %g and <= %g degrees", name, deg,
                           open_lo ? ">" : ">=", lo, hi);
  *rad = deg * EST_PI / 180.0;
  return 0;
}

int est_parse_model_options(const char* cmd, int argc, char** argv, int with_sun_search,
                            aerial_estimate_options* o) {
  int rc;
  if ((rc = cli_parse_sky_model(cmd, argc, argv, &o->sky_model, &o->ground_albedo))) return rc;
  if ((rc = parse_deg(cmd, argc, argv, "--circumsolar-deg", 0, 0, 45, &o->circumsolar_rad)))
    return rc;
  if (with_sun_search &&
      (rc = parse_deg(cmd, argc, argv, "--sun-search-deg", 0, 0, 180, &o->sun_search_rad)))
    return rc;
  if (with_sun_search && (rc = parse_deg(cmd, argc, argv, "--poor-fit-sun-moved-deg", 0, 1, 180,
                                         &o->poor_fit_sun_moved_rad)))
    return rc;
  if ((rc = cli_double(cmd, argc, argv, "--poor-fit-residual-rms", 0, &o->poor_fit_residual_rms)))
    return rc;
  if ((rc = cli_double(cmd, argc, argv, "--poor-fit-inlier-fraction", 0,
                       &o->poor_fit_inlier_fraction)))
    return rc;
  {
    const char* response = cli_flag(argc, argv, "--response");
    if (response) {
      if (strcmp(response, "auto") == 0)
        o->response_mode = AERIAL_RESPONSE_MODE_AUTO;
      else if (strcmp(response, "held") == 0)
        o->response_mode = AERIAL_RESPONSE_MODE_HELD;
      else if (strcmp(response, "fit") == 0)
        o->response_mode = AERIAL_RESPONSE_MODE_FIT_EXPONENT;
      else
        return cli_usage_error(cmd, "--response '%s': expected auto, held or fit", response);
    } else if (cli_has(argc, argv, "--response")) {
      return cli_usage_error(cmd, "--response needs a value (auto, held or fit)");
    }
  }
  if ((rc = cli_double(cmd, argc, argv, "--response-exponent", 0, &o->response_exponent)))
    return rc;
  if (cli_has(argc, argv, "--response-exponent") && o->response_mode != AERIAL_RESPONSE_MODE_HELD)
    return cli_usage_error(cmd, "--response-exponent: needs --response held");
  return 0; /* albedo, RMS and fraction ranges: the library's status message */
}

static double angle_between(aerial_direction a, aerial_direction b) {
  double c = cos(a.zenith_rad) * cos(b.zenith_rad) +
             sin(a.zenith_rad) * sin(b.zenith_rad) * cos(a.azimuth_rad - b.azimuth_rad);
  return acos(c > 1 ? 1 : c < -1 ? -1 : c);
}

int est_warnings(const aerial_estimate_result* r, const aerial_estimate_options* o,
                 aerial_direction given_sun, char w[EST_MAX_WARNINGS][EST_WARNING_CHARS]) {
  int n = 0;
  if (!(r->flags & AERIAL_ESTIMATE_POOR_FIT)) return 0;
  if (r->flags & AERIAL_ESTIMATE_NO_STRUCTURE)
    snprintf(w[n++], EST_WARNING_CHARS,
             "no usable sky structure (uniform, noise or too few distinct directions): T = %.3f "
             "means nothing, its sigma is infinite",
             r->turbidity);
  if (r->flags & AERIAL_ESTIMATE_HIGH_RESIDUAL)
    snprintf(w[n++], EST_WARNING_CHARS,
             "high residual: RMS log-luminance residual %.3f > %.3f "
             "(--poor-fit-residual-rms); the sky does not match the %s model with this sun",
             r->residual_rms, o->poor_fit_residual_rms, cli_sky_model_title(r->sky_model));
  if (r->flags & AERIAL_ESTIMATE_FEW_INLIERS) {
    const long long fitted = (long long)(r->samples_used - r->circumsolar_excluded);
    snprintf(w[n++], EST_WARNING_CHARS,
             "few inliers: %lld of %lld fitted samples (%.0f%%) < %.0f%% "
             "(--poor-fit-inlier-fraction)",
             (long long)r->inliers, fitted, fitted > 0 ? 100.0 * (double)r->inliers / fitted : 0.0,
             100.0 * o->poor_fit_inlier_fraction);
  }
  if (r->flags & AERIAL_ESTIMATE_AT_BOUND) {
    const int hw = r->sky_model == AERIAL_SKY_MODEL_HOSEK_WILKIE;
    const double lo = o->turbidity_min != 0 ? o->turbidity_min
                      : hw                  ? AERIAL_HOSEK_TURBIDITY_MIN
                                            : AERIAL_SKY_TURBIDITY_MIN;
    const double hi = o->turbidity_max != 0 ? o->turbidity_max
                      : hw                  ? AERIAL_HOSEK_TURBIDITY_MAX
                                            : AERIAL_SKY_TURBIDITY_MAX;
    snprintf(w[n++], EST_WARNING_CHARS, "T = %.3f at the %s model's bound [%g, %g]", r->turbidity,
             cli_sky_model_title(r->sky_model), lo, hi);
  }
  if (r->flags & AERIAL_ESTIMATE_SUN_MOVED)
    snprintf(w[n++], EST_WARNING_CHARS,
             "refined sun moved %.1f° from the given one (> %.1f°, --poor-fit-sun-moved-deg): "
             "zenith %.1f° azimuth %.1f° instead of %.1f° %.1f°",
             angle_between(r->sun, given_sun) * 180.0 / EST_PI,
             o->poor_fit_sun_moved_rad * 180.0 / EST_PI, r->sun.zenith_rad * 180.0 / EST_PI,
             r->sun.azimuth_rad * 180.0 / EST_PI, given_sun.zenith_rad * 180.0 / EST_PI,
             given_sun.azimuth_rad * 180.0 / EST_PI);
  if (r->flags & AERIAL_ESTIMATE_NOT_SEPARABLE)
    snprintf(w[n++], EST_WARNING_CHARS,
             "T and the camera response cannot be told apart on this frame (response exponent "
             "%.3f, correlation with T %.2f): T = %.3f is not determined; give the camera's "
             "response (--response held --response-exponent P) or more of the sky",
             r->response_exponent, r->turbidity_response_correlation, r->turbidity);
  if (r->flags & AERIAL_ESTIMATE_NEAR_BOUND)
    snprintf(w[n++], EST_WARNING_CHARS,
             "T = %.3f lies within one sigma (%.3f) of the fitted range's bound: the sky does not "
             "decide T inside the model's domain",
             r->turbidity, r->turbidity_sigma);
  if (r->flags & AERIAL_ESTIMATE_SUN_MISMATCH)
    snprintf(w[n++], EST_WARNING_CHARS,
             "the sky points to another sun: a sun far from the one used fits with %.0f%% of its "
             "residual; the sun's direction or the projection (--projection, --north-deg, "
             "--fov-deg, --mirrored) is likely wrong",
             100.0 * r->sun_mismatch_cost_ratio);
  if (n == 0) /* a reason this CLI does not know yet */
    snprintf(w[n++], EST_WARNING_CHARS, "poor fit (flags 0x%x): do not trust T",
             (unsigned)r->flags);
  return n;
}

void est_print_warnings(const char* prefix, char w[][EST_WARNING_CHARS], int count) {
  int i;
  fflush(stdout);
  for (i = 0; i < count; ++i) fprintf(stderr, "warning: %s%s\n", prefix, w[i]);
}

int est_parse_sun_angles(const char* cmd, int argc, char** argv, aerial_direction* sun,
                         int* given) {
  int have_z = cli_has(argc, argv, "--sun-zenith-deg"),
      have_a = cli_has(argc, argv, "--sun-azimuth-deg");
  double z = 0, a = 0;
  int rc;
  *given = 0;
  if (!have_z && !have_a) return 0;
  if (have_z != have_a)
    return cli_usage_error(cmd, "--sun-zenith-deg and --sun-azimuth-deg go together");
  if ((rc = cli_double(cmd, argc, argv, "--sun-zenith-deg", 1, &z))) return rc;
  if ((rc = cli_double(cmd, argc, argv, "--sun-azimuth-deg", 1, &a))) return rc;
  sun->zenith_rad = z * EST_PI / 180.0;
  sun->azimuth_rad = a * EST_PI / 180.0;
  *given = 1;
  return 0;
}

/* Summary warnings of all runs: one run's own; with several, each reason once with the runs that
 * had it (the text of the first). */
static int summary_warnings(const aerial_estimate_result* r, int runs,
                            const aerial_estimate_options* o, aerial_direction given_sun,
                            char out[EST_MAX_WARNINGS][EST_WARNING_CHARS]) {
  static const uint32_t kinds[EST_MAX_WARNINGS] = {
      AERIAL_ESTIMATE_HIGH_RESIDUAL, AERIAL_ESTIMATE_FEW_INLIERS, AERIAL_ESTIMATE_AT_BOUND,
      AERIAL_ESTIMATE_SUN_MOVED, AERIAL_ESTIMATE_NO_STRUCTURE};
  int n = 0, kind, i;
  char w[EST_MAX_WARNINGS][EST_WARNING_CHARS];
  if (runs == 1) return est_warnings(&r[0], o, given_sun, out);
  for (kind = 0; kind < EST_MAX_WARNINGS; ++kind) {
    int count = 0, first = -1;
    for (i = 0; i < runs; ++i)
      if ((r[i].flags & AERIAL_ESTIMATE_POOR_FIT) && (r[i].flags & kinds[kind])) {
        if (first < 0) first = i;
        ++count;
      }
    if (first >= 0) {
      aerial_estimate_result one = r[first];
      one.flags = AERIAL_ESTIMATE_POOR_FIT | kinds[kind];
      est_warnings(&one, o, given_sun, w);
      if (count == 1)
        snprintf(out[n++], EST_WARNING_CHARS, "run %d: %.250s", first, w[0]);
      else
        snprintf(out[n++], EST_WARNING_CHARS, "%d of %d runs (first: run %d): %.250s", count, runs,
                 first, w[0]);
    }
  }
  return n;
}

static void mean_std(const aerial_estimate_result* r, int runs, int attenuation, double* mean,
                     double* sd) {
  double sum = 0, sum2 = 0;
  int i;
  for (i = 0; i < runs; ++i) {
    const double t = attenuation ? r[i].attenuation_turbidity : r[i].turbidity;
    sum += t, sum2 += t * t;
  }
  *mean = sum / runs;
  *sd = runs > 1 ? sqrt(fmax(0.0, (sum2 - runs * *mean * *mean) / (runs - 1))) : 0.0;
}

void est_print(int json, const aerial_estimate_result* r, int runs, double seconds_total,
               int with_airlight, const aerial_estimate_options* o, aerial_direction given_sun) {
  double mean, sd, att_mean, att_sd;
  char summary[EST_MAX_WARNINGS][EST_WARNING_CHARS];
  const int n_summary = summary_warnings(r, runs, o, given_sun, summary);
  const int hw = o->sky_model == AERIAL_SKY_MODEL_HOSEK_WILKIE;
  int i, k;
  mean_std(r, runs, 0, &mean, &sd);
  mean_std(r, runs, 1, &att_mean, &att_sd);
  if (json) {
    cli_json j = {0, {0}};
    json_begin_object(&j, NULL);
    json_begin_array(&j, "runs");
    for (i = 0; i < runs; ++i) {
      char w[EST_MAX_WARNINGS][EST_WARNING_CHARS];
      const int nw = est_warnings(&r[i], o, given_sun, w);
      json_begin_object(&j, NULL);
      json_number(&j, "turbidity", r[i].turbidity);
      json_number(&j, "turbidity_sigma", r[i].turbidity_sigma);
      json_int(&j, "samples_used", r[i].samples_used);
      json_int(&j, "inliers", r[i].inliers);
      json_int(&j, "iterations", r[i].iterations);
      json_number(&j, "cost", r[i].final_cost);
      json_string(&j, "termination", est_termination_name(r[i].termination));
      json_number(&j, "sun_zenith_deg", r[i].sun.zenith_rad * 180.0 / EST_PI);
      json_number(&j, "sun_azimuth_deg", r[i].sun.azimuth_rad * 180.0 / EST_PI);
      if (with_airlight) {
        if (r[i].flags & AERIAL_ESTIMATE_AIRLIGHT_SET) {
          json_numbers(&j, "airlight_rgb", r[i].airlight_rgb, 3);
        } else {
          double none[3] = {NAN, NAN, NAN}; /* no horizon band in view: nulls */
          json_numbers(&j, "airlight_rgb", none, 3);
        }
      }
      json_bool(&j, "robust_used", r[i].robust_used);
      json_string(&j, "sky_model", aerial_sky_model_name(r[i].sky_model));
      json_number(&j, "ground_albedo", r[i].ground_albedo);
      json_number(&j, "attenuation_turbidity", r[i].attenuation_turbidity);
      json_number(&j, "attenuation_turbidity_sigma", r[i].attenuation_turbidity_sigma);
      json_number(&j, "residual_rms", r[i].residual_rms);
      json_number(&j, "model_sigma", r[i].model_sigma);
      json_number(&j, "response_exponent", r[i].response_exponent);
      json_number(&j, "response_exponent_sigma", r[i].response_exponent_sigma);
      json_number(&j, "turbidity_response_correlation", r[i].turbidity_response_correlation);
      json_number(&j, "turbidity_sigma_fit", r[i].turbidity_sigma_fit);
      json_number(&j, "turbidity_sigma_sky", r[i].turbidity_sigma_sky);
      json_number(&j, "sun_mismatch_cost_ratio", r[i].sun_mismatch_cost_ratio);
      json_int(&j, "circumsolar_excluded", r[i].circumsolar_excluded);
      json_bool(&j, "poor_fit", (r[i].flags & AERIAL_ESTIMATE_POOR_FIT) != 0);
      json_begin_array(&j, "warnings");
      for (k = 0; k < nw; ++k) json_string(&j, NULL, w[k]);
      json_end_array(&j);
      json_end_object(&j);
    }
    json_end_array(&j);
    json_number(&j, "turbidity_mean", mean);
    json_number(&j, "turbidity_std", sd);
    json_number(&j, "seconds_per_run", seconds_total / runs);
    json_string(&j, "sky_model", aerial_sky_model_name(o->sky_model));
    json_number(&j, "ground_albedo", o->ground_albedo);
    json_number(&j, "attenuation_turbidity_mean", att_mean);
    json_number(&j, "attenuation_turbidity_std", att_sd);
    json_begin_array(&j, "warnings");
    for (k = 0; k < n_summary; ++k) json_string(&j, NULL, summary[k]);
    json_end_array(&j);
    json_end_object(&j);
    json_finish(&j);
  } else {
    printf("T = %.4f", mean);
    if (runs > 1)
      printf(" ± %.4f (std of %d runs)", sd, runs);
    else
      printf(" (σ_T %.4f)", r[0].turbidity_sigma);
    if (hw) {
      printf(" Hosek–Wilkie (ground albedo %g), attenuation T = %.4f", o->ground_albedo, att_mean);
      if (runs > 1)
        printf(" ± %.4f", att_sd);
      else
        printf(" (σ %.4f)", r[0].attenuation_turbidity_sigma);
    }
    printf(", %lld samples, %lld inliers, %s%s, sun zenith %.2f° azimuth %.2f°, %.1f µs/run\n",
           (long long)r[0].samples_used, (long long)r[0].inliers,
           est_termination_name(r[0].termination), r[0].robust_used ? ", RANSAC" : "",
           r[0].sun.zenith_rad * 180.0 / EST_PI, r[0].sun.azimuth_rad * 180.0 / EST_PI,
           1e6 * seconds_total / runs);
    printf("residual RMS %.4f (log luminance), %lld samples within %.1f° of the sun not fitted\n",
           r[0].residual_rms, (long long)r[0].circumsolar_excluded,
           o->circumsolar_rad * 180.0 / EST_PI);
    if (with_airlight && (r[0].flags & AERIAL_ESTIMATE_AIRLIGHT_SET))
      printf("airlight (linear RGB) %.4f %.4f %.4f\n", r[0].airlight_rgb[0], r[0].airlight_rgb[1],
             r[0].airlight_rgb[2]);
  }
  est_print_warnings("", summary, n_summary);
}

/* The frame's own occluder mask (aerial_sky_mask_compute with the defaults) into a new R8 buffer.
 */
static int auto_mask(const char* cmd, const aerial_image_view* frame, const aerial_projection* proj,
                     aerial_image_view* out, unsigned char** buffer) {
  aerial_status s;
  *buffer = (unsigned char*)malloc((size_t)frame->width * (size_t)frame->height);
  if (!*buffer) {
    fprintf(stderr, "aerial %s: out of memory\n", cmd);
    return CLI_EXIT_FAILURE;
  }
  memset(out, 0, sizeof *out);
  out->data = *buffer;
  out->width = frame->width;
  out->height = frame->height;
  out->stride_bytes = frame->width;
  out->format = AERIAL_PIXEL_FORMAT_R8;
  out->transfer = AERIAL_TRANSFER_FUNCTION_LINEAR;
  if ((s = aerial_sky_mask_compute(frame, 1, proj, NULL, out)) != AERIAL_OK)
    return cli_status_error(cmd, s);
  return 0;
}

/* Mask image (any 8-bit format) → R8, non-zero first channel = sky. */
static int load_mask(const char* cmd, const char* path, int w, int h, aerial_image_view* out,
                     unsigned char** buffer) {
  aerial_image* owner = NULL;
  aerial_image_view m;
  aerial_status s = cli_image_load(NULL, path, &owner, &m);
  int x, y, bpp;
  if (s != AERIAL_OK) return cli_status_error(cmd, s);
  if (m.width != w || m.height != h) {
    aerial_image_destroy(owner);
    return cli_usage_error(cmd, "--mask %s: %dx%d, expected the frame's size %dx%d", path, m.width,
                           m.height, w, h);
  }
  bpp = aerial_pixel_format_bytes(m.format);
  *buffer = (unsigned char*)malloc((size_t)w * h);
  if (!*buffer) {
    aerial_image_destroy(owner);
    fprintf(stderr, "aerial %s: out of memory\n", cmd);
    return CLI_EXIT_FAILURE;
  }
  for (y = 0; y < h; ++y) {
    const unsigned char* row = (const unsigned char*)m.data + m.stride_bytes * y;
    for (x = 0; x < w; ++x) {
      const unsigned char* px = row + (size_t)x * bpp;
      int on;
      if (m.format == AERIAL_PIXEL_FORMAT_RGB32F || m.format == AERIAL_PIXEL_FORMAT_RGBA32F ||
          m.format == AERIAL_PIXEL_FORMAT_R32F)
        on = *(const float*)px > 0.0f;
      else
        on = px[0] != 0;
      (*buffer)[(size_t)y * w + x] = on ? 255 : 0;
    }
  }
  aerial_image_destroy(owner);
  out->data = *buffer;
  out->width = w;
  out->height = h;
  out->stride_bytes = w;
  out->format = AERIAL_PIXEL_FORMAT_R8;
  out->transfer = AERIAL_TRANSFER_FUNCTION_LINEAR;
  return 0;
}

static const cli_flag_spec k_estimate_flags[] = {
    CLI_FLAGS_INCLUDE(cli_camera_profile_flags),
    CLI_FLAGS_INCLUDE(cli_projection_flags),
    {"--sun-zenith-deg", CLI_NUMBER, "Z", "sun zenith angle (with --sun-azimuth-deg)", NULL, NULL},
    {"--sun-azimuth-deg", CLI_NUMBER, "A", "sun azimuth, clockwise from north", NULL, NULL},
    {"--utc", CLI_TEXT, "TIME", "the sun from the time (ISO 8601) and --lat/--lon", NULL, NULL},
    {"--lat", CLI_NUMBER, "DEG", "latitude, north positive (with --utc)", NULL, NULL},
    {"--lon", CLI_NUMBER, "DEG", "longitude, east positive (with --utc)", NULL, NULL},
    {"--elevation-m", CLI_NUMBER, "H", "observer elevation, metres (with --utc)", NULL, NULL},
    {"--detect-sun", CLI_SWITCH, NULL, "find the sun in the frame", NULL, NULL},
    CLI_FLAGS_INCLUDE(est_image_flags),
    CLI_FLAGS_INCLUDE(est_run_flags),
    {"--mask", CLI_TEXT, "FILE|auto|none",
     "image whose first channel is 0 where the frame is not sky; auto: the frame's own sky-mask",
     "none", NULL},
    CLI_FLAGS_INCLUDE(est_model_flags),
    CLI_FLAGS_INCLUDE(est_sun_search_flags),
    CLI_FLAGS_INCLUDE(cli_json_flag),
    CLI_FLAGS_END};

static const cli_command k_estimate = {
    "estimate",
    "estimate IMAGE (--sun-zenith-deg Z --sun-azimuth-deg A | --utc TIME --lat DEG --lon DEG |\n"
    "       --detect-sun) [flags]",
    k_estimate_flags,
    "Turbidity from a sky frame (Eq. 9 against the Preetham or Hosek–Wilkie sky); run k\n"
    "uses seed S + k. Samples within C of the sun are not fitted; --refine-sun searches the\n"
    "sun within D first (--refine-sun-azimuth: only its azimuth, for a sun from --utc). A\n"
    "poor fit (residual RMS > X, inliers < F, T at the model's bound, or the refined sun\n"
    "moved > M) prints 'warning: ...' lines on stderr (exit status 0).\n"
    "attenuation_turbidity is the Preetham T that drives Γ and LUTs (= T for Preetham).\n"
    "--camera FILE: the sampled pixels are linearised through the camera profile (its response\n"
    "replaces the fitted exponent) and its geometry replaces the projection flags.\n",
    est_defaults};

int cmd_estimate(int argc, char** argv) {
  const char* cmd = "estimate";
  const char* path;
  const char* mask_path;
  aerial_image_view img, mask;
  aerial_image* img_image = NULL;
  unsigned char* mask_buffer = NULL;
  aerial_projection proj;
  aerial_estimate_options o;
  aerial_estimate_result* results = NULL;
  aerial_camera_profile* profile = NULL;
  aerial_direction sun = {0, 0};
  aerial_status s;
  uint64_t seed = 1;
  int rc, runs = 1, k, given = 0, modes;
  double t0;
  if ((rc = cli_begin(&k_estimate, argc, argv)) != CLI_CONTINUE) return rc;
  path = cli_positional(argc, argv, &k_estimate);
  mask_path = cli_flag(argc, argv, "--mask");
  if (!path) return cli_usage_error(cmd, "IMAGE is required");
  aerial_estimate_options_defaults(&o);
  if ((rc = est_parse_options(cmd, argc, argv, 1, &o, &runs, &seed))) return rc;
  if ((rc = est_parse_sun_angles(cmd, argc, argv, &sun, &given))) return rc;
  modes = given + (cli_has(argc, argv, "--utc") ? 1 : 0) +
          (cli_has(argc, argv, "--detect-sun") ? 1 : 0);
  if (modes != 1)
    return cli_usage_error(cmd,
                           "give exactly one sun: --sun-zenith-deg/--sun-azimuth-deg, --utc with "
                           "--lat/--lon, or --detect-sun");
  if (cli_has(argc, argv, "--utc")) {
    aerial_sun_query q;
    aerial_sun_position pos;
    const char* utc = cli_flag(argc, argv, "--utc");
    aerial_sun_query_defaults(&q);
    if (!utc)
      return cli_usage_error(cmd, "--utc needs a value (ISO 8601, e.g. 2013-05-27T15:45:00Z)");
    if ((s = aerial_utc_parse(utc, &q.unix_time_s)) != AERIAL_OK) return cli_status_error(cmd, s);
    if ((rc = cli_double(cmd, argc, argv, "--lat", 1, &q.latitude_deg))) return rc;
    if ((rc = cli_double(cmd, argc, argv, "--lon", 1, &q.longitude_deg))) return rc;
    if ((rc = cli_double(cmd, argc, argv, "--elevation-m", 0, &q.elevation_m))) return rc;
    pos.struct_size = sizeof pos;
    if ((s = aerial_sun_position_compute(&q, &pos)) != AERIAL_OK) return cli_status_error(cmd, s);
    sun.zenith_rad = pos.apparent_zenith_rad; /* the sky camera sees the refracted sun */
    sun.azimuth_rad = pos.azimuth_rad;
  }
  if ((rc = cli_load_camera(cmd, argc, argv, NULL, &profile))) return rc;
  o.camera_profile = profile;
  if ((s = cli_image_load(NULL, path, &img_image, &img)) != AERIAL_OK) {
    aerial_camera_profile_destroy(profile);
    return cli_status_error(cmd, s);
  }
  if ((rc = cli_parse_frame_projection(cmd, argc, argv, img.width, img.height, profile, &proj)))
    goto done;
  if (cli_has(argc, argv, "--detect-sun")) {
    double confidence = 0;
    if ((s = aerial_sun_detect(&img, &proj, &sun, &confidence)) != AERIAL_OK) {
      rc = cli_status_error(cmd, s);
      goto done;
    }
    if (!cli_has(argc, argv, "--json"))
      printf("sun detected at zenith %.2f° azimuth %.2f° (confidence %.2f)\n",
             sun.zenith_rad * 180.0 / EST_PI, sun.azimuth_rad * 180.0 / EST_PI, confidence);
  }
  if (!mask_path && cli_has(argc, argv, "--mask")) {
    rc = cli_usage_error(cmd, "--mask needs a value (FILE, auto or none)");
    goto done;
  }
  if (mask_path && strcmp(mask_path, "auto") == 0) {
    /* the occluders the frame itself shows (aerial sky-mask of this one frame) */
    if ((rc = auto_mask(cmd, &img, &proj, &mask, &mask_buffer))) goto done;
    o.sky_mask = &mask;
  } else if (mask_path && strcmp(mask_path, "none") != 0) {
    if ((rc = load_mask(cmd, mask_path, img.width, img.height, &mask, &mask_buffer))) goto done;
    o.sky_mask = &mask;
  }
  results = (aerial_estimate_result*)calloc((size_t)runs, sizeof *results);
  if (!results) {
    fprintf(stderr, "aerial %s: out of memory\n", cmd);
    rc = CLI_EXIT_FAILURE;
    goto done;
  }
  t0 = now_s();
  for (k = 0; k < runs; ++k) {
    o.seed = seed + (uint64_t)k;
    aerial_estimate_result_defaults(&results[k]);
    if ((s = aerial_turbidity_estimate(&img, &proj, sun, &o, &results[k])) != AERIAL_OK) {
      rc = cli_status_error(cmd, s);
      goto done;
    }
  }
  est_print(cli_has(argc, argv, "--json"), results, runs, now_s() - t0, 1, &o, sun);
  rc = 0;
done:
  free(results);
  free(mask_buffer);
  aerial_image_destroy(img_image);
  aerial_camera_profile_destroy(profile);
  return rc;
}
