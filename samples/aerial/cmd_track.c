/* aerial track: turbidity over a video or an image sequence (docs/cli.md), one JSON line per frame.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "commands.h"
#include "estimate_common.h"

static const double k_deg = 3.14159265358979323846 / 180.0;

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static const cli_flag_spec k_track_flags[] = {
    CLI_FLAGS_INCLUDE(cli_camera_profile_flags),
    CLI_FLAGS_INCLUDE(cli_projection_flags),
    {"--sun-zenith-deg", CLI_NUMBER, "Z", "a fixed sun: zenith angle (with --sun-azimuth-deg)",
     NULL, NULL},
    {"--sun-azimuth-deg", CLI_NUMBER, "A", "a fixed sun: azimuth, clockwise from north", NULL,
     NULL},
    {"--utc-start", CLI_TEXT, "TIME", "the sun per frame from the time of frame 0 (ISO 8601)", NULL,
     NULL},
    {"--fps", CLI_NUMBER, "F", "frames per second (default: the video's)", NULL, NULL},
    {"--lat", CLI_NUMBER, "DEG", "latitude, north positive (with --utc-start)", NULL, NULL},
    {"--lon", CLI_NUMBER, "DEG", "longitude, east positive (with --utc-start)", NULL, NULL},
    {"--elevation-m", CLI_NUMBER, "H", "observer elevation, metres (with --utc-start)", NULL, NULL},
    {"--samples", CLI_INTEGER, "N", "sky samples drawn per estimated frame", NULL, NULL},
    {"--seed", CLI_INTEGER, "S", "random seed, a non-negative integer", "1", NULL},
    {"--robust", CLI_TEXT, "auto|off|ransac", "outlier handling", NULL, NULL},
    CLI_FLAGS_INCLUDE(cli_atmosphere_flags),
    CLI_FLAGS_INCLUDE(est_model_flags),
    CLI_FLAGS_INCLUDE(cli_json_flag),
    CLI_FLAGS_END};

static const cli_command k_track = {
    "track",
    "track (VIDEO | 'frames/*.png')\n"
    "       (--sun-zenith-deg Z --sun-azimuth-deg A | --utc-start TIME --fps F --lat DEG --lon "
    "DEG)\n"
    "       [flags]",
    k_track_flags,
    "Filtered turbidity per frame; frames whose sky did not change are not re-estimated, and\n"
    "lut_rebuilt says when the attenuation texture must be refilled (Γ moved by > 1/1024).\n"
    "The filter runs on the attenuation T (the Preetham T that drives Γ; for Hosek–Wilkie the\n"
    "Preetham equivalent of each frame's fit). Poor fits print 'warning: frame N: ...' lines\n"
    "on stderr. Each frame also reports what to render it with: the atmosphere (T with\n"
    "--height-m and --model) and the filtered airlight (linear RGB), for 'aerial lut' and\n"
    "'aerial apply'. --json prints one JSON object per frame per line.\n"
    "A source that names an existing file is that file ('clip[1].avi' is never clip1.avi);\n"
    "otherwise one with *, ? or [...] is a pattern of image files, read in sorted order.\n",
    est_defaults};

int cmd_track(int argc, char** argv) {
  const char* cmd = "track";
  const char* source;
  const char* robust;
  int json;
  int rc, frame_no = 0, fixed_sun, have_state = 0;
  double fps = 0, sun_zenith_deg = 0, sun_azimuth_deg = 0, utc_start = 0;
  aerial_sun_query query;
  aerial_estimate_options opt;
  aerial_tracker_options topt;
  aerial_atmosphere atm;
  aerial_context* ctx = NULL;
  aerial_tracker* tracker = NULL;
  aerial_camera_profile* profile = NULL;
  aerial_video* video = NULL;
  aerial_status s;
  if ((rc = cli_begin(&k_track, argc, argv)) != CLI_CONTINUE) return rc;
  source = cli_positional(argc, argv, &k_track);
  robust = cli_flag(argc, argv, "--robust");
  json = cli_has(argc, argv, "--json");
  if (!source)
    return cli_usage_error(cmd, "a VIDEO file or a quoted 'frames/*.png' pattern is required");
  fixed_sun = cli_has(argc, argv, "--sun-zenith-deg") || cli_has(argc, argv, "--sun-azimuth-deg");
  if (fixed_sun == cli_has(argc, argv, "--utc-start"))
    return cli_usage_error(
        cmd,
        "give either --sun-zenith-deg/--sun-azimuth-deg or --utc-start with --fps, --lat, --lon");
  aerial_estimate_options_defaults(&opt);
  {
    int samples = (int)opt.sample_count;
    if ((rc = cli_int(cmd, argc, argv, "--samples", 0, &samples))) return rc;
    opt.sample_count = samples;
  }
  {
    double seed = cli_default_number("--seed");
    if ((rc = cli_double(cmd, argc, argv, "--seed", 0, &seed))) return rc;
    if (seed < 0 || seed != floor(seed))
      return cli_usage_error(cmd, "--seed: expected a non-negative integer");
    opt.seed = (uint64_t)seed;
  }
  if (robust) {
    if (strcmp(robust, "auto") == 0)
      opt.robust_mode = AERIAL_ROBUST_MODE_AUTO;
    else if (strcmp(robust, "off") == 0)
      opt.robust_mode = AERIAL_ROBUST_MODE_OFF;
    else if (strcmp(robust, "ransac") == 0)
      opt.robust_mode = AERIAL_ROBUST_MODE_RANSAC;
    else
      return cli_usage_error(cmd, "--robust '%s': expected auto, off or ransac", robust);
  }
  if ((rc = est_parse_model_options(cmd, argc, argv, 0, &opt))) return rc;
  /* the atmosphere the tracker reports: --height-m and --model (as for lut and apply) */
  if ((rc = cli_parse_atmosphere(cmd, argc, argv, 0, &atm))) return rc;
  aerial_tracker_options_defaults(&topt);
  topt.observer_height_m = atm.observer_height_m;
  topt.scattering_model = atm.scattering_model;
  if ((rc = cli_double(cmd, argc, argv, "--fps", 0, &fps))) return rc;
  if (cli_has(argc, argv, "--fps") && !(fps > 0))
    return cli_usage_error(cmd, "--fps %g: must be > 0", fps);
  if (fixed_sun) {
    if ((rc = cli_double(cmd, argc, argv, "--sun-zenith-deg", 1, &sun_zenith_deg))) return rc;
    if ((rc = cli_double(cmd, argc, argv, "--sun-azimuth-deg", 1, &sun_azimuth_deg))) return rc;
  } else {
    const char* utc = cli_flag(argc, argv, "--utc-start");
    aerial_sun_query_defaults(&query);
    if (!utc)
      return cli_usage_error(cmd,
                             "--utc-start needs a value (ISO 8601, e.g. 2013-05-27T15:45:00Z)");
    if ((s = aerial_utc_parse(utc, &utc_start)) != AERIAL_OK) return cli_status_error(cmd, s);
    if ((rc = cli_double(cmd, argc, argv, "--lat", 1, &query.latitude_deg))) return rc;
    if ((rc = cli_double(cmd, argc, argv, "--lon", 1, &query.longitude_deg))) return rc;
    if ((rc = cli_double(cmd, argc, argv, "--elevation-m", 0, &query.elevation_m))) return rc;
  }
  if ((s = aerial_video_open(NULL, source, &video)) != AERIAL_OK) return cli_status_error(cmd, s);
  if (!(fps > 0)) {
    aerial_video_fps(video, &fps);
    if (!(fps > 0)) {
      if (!fixed_sun) {
        aerial_video_destroy(video);
        return cli_usage_error(cmd, "--fps is required for an image sequence with --utc-start");
      }
      fps = 1.0;
    }
  }
  s = aerial_context_create(NULL, &ctx);
  if (s != AERIAL_OK) {
    rc = cli_status_error(cmd, s);
    goto done;
  }
  /* the profile's sensitivity on the tracker's context; the tracker keeps its own copy */
  if ((rc = cli_load_camera(cmd, argc, argv, ctx, &profile))) goto done;
  topt.camera_profile = profile;
  s = aerial_tracker_create(ctx, &topt, &tracker);
  if (s != AERIAL_OK) {
    rc = cli_status_error(cmd, s);
    goto done;
  }
  for (;;) {
    aerial_image* frame = NULL;
    aerial_image_view img;
    aerial_projection proj;
    aerial_direction sun;
    aerial_tracker_result res;
    aerial_estimate_result est;
    aerial_atmosphere render_atm;
    int32_t has = 0;
    const double t = frame_no / fps;
    double t0;
    if ((s = aerial_video_read(video, &frame, &has)) != AERIAL_OK) {
      rc = cli_status_error(cmd, s);
      goto done;
    }
    if (!has) break;
    aerial_image_borrow(frame, &img);
    if ((rc = cli_parse_frame_projection(cmd, argc, argv, img.width, img.height, profile, &proj))) {
      aerial_image_destroy(frame);
      goto done;
    }
    if (fixed_sun) {
      sun.zenith_rad = sun_zenith_deg * k_deg;
      sun.azimuth_rad = sun_azimuth_deg * k_deg;
    } else {
      aerial_sun_position pos;
      pos.struct_size = sizeof pos;
      query.unix_time_s = utc_start + t;
      if ((s = aerial_sun_position_compute(&query, &pos)) != AERIAL_OK) {
        aerial_image_destroy(frame);
        rc = cli_status_error(cmd, s);
        goto done;
      }
      sun.zenith_rad = pos.apparent_zenith_rad;
      sun.azimuth_rad = pos.azimuth_rad;
    }
    aerial_tracker_result_defaults(&res);
    aerial_estimate_result_defaults(&est);
    aerial_atmosphere_defaults(&render_atm);
    t0 = now_s();
    s = aerial_tracker_update(tracker, &img, &proj, sun, t, &opt, &res, &est);
    aerial_image_destroy(frame);
    if (s == AERIAL_OK) s = aerial_tracker_atmosphere(tracker, &render_atm);
    if (s == AERIAL_ERROR_NO_DATA) {
      /* no usable sky in any frame so far (a dark or covered start): report the frame as not
       * estimated and go on; the video may show sky later */
      fflush(stdout);
      fprintf(stderr, "warning: frame %d: %s\n", frame_no, aerial_last_error());
      if (json) {
        cli_json j = {0, {0}};
        json_begin_object(&j, NULL);
        json_int(&j, "frame", frame_no);
        json_number(&j, "time_s", t);
        json_number(&j, "turbidity", NAN);
        json_number(&j, "turbidity_sigma", NAN);
        json_bool(&j, "estimated", 0);
        json_bool(&j, "lut_rebuilt", 0);
        json_number(&j, "lut_turbidity", NAN);
        json_number(&j, "seconds", now_s() - t0);
        json_number(&j, "airlight_rgb", NAN); /* null: nothing measured yet */
        json_end_object(&j);
        json_finish(&j);
      } else {
        printf("frame %4d  t %7.2f s  no usable sky yet\n", frame_no, t);
      }
      ++frame_no;
      continue;
    }
    if (s != AERIAL_OK) {
      rc = cli_status_error(cmd, s);
      goto done;
    }
    have_state = 1;
    {
      const int estimated = res.estimated && est.termination != AERIAL_TERMINATION_FAILURE;
      char w[EST_MAX_WARNINGS][EST_WARNING_CHARS];
      char prefix[32];
      const int nw = estimated ? est_warnings(&est, &opt, sun, w) : 0;
      int k;
      if (json) {
        cli_json j = {0, {0}};
        json_begin_object(&j, NULL);
        json_int(&j, "frame", frame_no);
        json_number(&j, "time_s", t);
        json_number(&j, "turbidity", res.turbidity);
        json_number(&j, "turbidity_sigma", res.turbidity_sigma);
        json_bool(&j, "estimated", res.estimated);
        json_bool(&j, "lut_rebuilt", res.lut_rebuilt);
        json_bool(&j, "measurement_held", res.measurement_held);
        json_bool(&j, "filter_restarted", res.filter_restarted);
        json_number(&j, "lut_turbidity", res.lut_turbidity);
        json_number(&j, "seconds", now_s() - t0);
        json_string(&j, "sky_model", aerial_sky_model_name(res.sky_model));
        json_number(&j, "ground_albedo", opt.ground_albedo);
        json_number(&j, "attenuation_turbidity", res.attenuation_turbidity);
        json_number(&j, "attenuation_turbidity_sigma", res.attenuation_turbidity_sigma);
        /* what to render the frame with: the tracker's atmosphere and filtered airlight */
        json_number(&j, "observer_height_m", render_atm.observer_height_m);
        json_string(&j, "model", aerial_scattering_model_name(render_atm.scattering_model));
        if (res.airlight_valid) {
          json_begin_array(&j, "airlight_rgb");
          for (k = 0; k < 3; ++k) json_number(&j, NULL, res.airlight_rgb[k]);
          json_end_array(&j);
        } else {
          json_number(&j, "airlight_rgb", NAN);
        }
        /* this frame's fit (null when the frame was not estimated) */
        json_number(&j, "frame_turbidity", estimated ? est.turbidity : NAN);
        json_number(&j, "residual_rms", estimated ? est.residual_rms : NAN);
        json_number(&j, "circumsolar_excluded", estimated ? (double)est.circumsolar_excluded : NAN);
        json_bool(&j, "poor_fit", estimated && (est.flags & AERIAL_ESTIMATE_POOR_FIT));
        json_begin_array(&j, "warnings");
        for (k = 0; k < nw; ++k) json_string(&j, NULL, w[k]);
        json_end_array(&j);
        json_end_object(&j);
        json_finish(&j);
      } else {
        printf("frame %4d  t %7.2f s  T %.4f ± %.4f", frame_no, t, res.turbidity,
               res.turbidity_sigma);
        if (opt.sky_model == AERIAL_SKY_MODEL_HOSEK_WILKIE) {
          if (estimated)
            printf("  (attenuation T; Hosek–Wilkie T %.4f)", est.turbidity);
          else
            printf("  (attenuation T)");
        }
        printf("  %s%s%s\n", res.estimated ? "estimated" : "skipped  ",
               res.measurement_held   ? "  jump held"
               : res.filter_restarted ? "  restarted"
                                      : "",
               res.lut_rebuilt ? "  LUT rebuilt" : "");
      }
      snprintf(prefix, sizeof prefix, "frame %d: ", frame_no);
      est_print_warnings(prefix, w, nw);
    }
    ++frame_no;
  }
  if (frame_no == 0)
    rc = cli_usage_error(cmd, "'%s' has no frames", source);
  else if (!have_state)
    rc = cli_usage_error(cmd, "'%s': no usable sky in any of its %d frames", source, frame_no);
done:
  aerial_camera_profile_destroy(profile);
  aerial_tracker_destroy(tracker);
  aerial_context_destroy(ctx);
  aerial_video_destroy(video);
  return rc;
}
