/* aerial calibrate-response and merge-hdr: a camera's response from an exposure bracket, and the
 * bracket merged into a linear EXR (docs/cli.md). The computation is the tools library's
 * (tools/include/aerial_tools/response.h); images are read and written through aerial.h. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aerial_tools/response.h"
#include "cli.h"
#include "commands.h"
#include "response_profile.h"

static int tools_defaults(const char* flag, char* buf, size_t cap) {
  aerial_tools_response_options o;
  aerial_tools_response_options_defaults(&o);
  if (strcmp(flag, "--dark-code") == 0) return snprintf(buf, cap, "%d", o.dark_code) > 0;
  if (strcmp(flag, "--clip-code") == 0) return snprintf(buf, cap, "%d", o.clip_code) > 0;
  if (strcmp(flag, "--degree") == 0) return snprintf(buf, cap, "%d", o.degree) > 0;
  if (strcmp(flag, "--samples") == 0)
    return snprintf(buf, cap, "%lld", (long long)o.sample_count) > 0;
  if (strcmp(flag, "--seed") == 0)
    return snprintf(buf, cap, "%llu", (unsigned long long)o.seed) > 0;
  if (strcmp(flag, "--gamma") == 0) return snprintf(buf, cap, "%g", o.reference_gamma) > 0;
  if (strcmp(flag, "--min-frame-samples") == 0)
    return snprintf(buf, cap, "%lld", (long long)o.min_frame_samples) > 0;
  return 0;
}

static const cli_flag_spec k_bracket_flags[] = {
    {"--exposure-times", CLI_TEXT, "T1,T2,..",
     "exposure times in seconds, one per frame (known "
     "times: Debevec or Robertson)",
     NULL, NULL},
    {"--method", CLI_TEXT, "M",
     "mitsunaga-nayar (unknown ratios) | debevec | robertson (known "
     "times)",
     "mitsunaga-nayar, debevec with --exposure-times", NULL},
    {"--dark-code", CLI_INTEGER, "D", "codes below D are near-black: not used", NULL, NULL},
    {"--clip-code", CLI_INTEGER, "C", "codes above C are clipped: not used", NULL, NULL},
    {"--mask", CLI_TEXT, "FILE",
     "image whose first channel is 0 where the frame is not sky (not "
     "sampled, not counted)",
     NULL, NULL},
    {"--samples", CLI_INTEGER, "N", "pixels sampled for Mitsunaga-Nayar", NULL, NULL},
    {"--seed", CLI_INTEGER, "S", "seed of the pixel sampling", NULL, NULL},
    {"--degree", CLI_INTEGER, "N", "Mitsunaga-Nayar polynomial degree (0: the best fit of 2-7)",
     NULL, NULL},
    {"--gamma", CLI_NUMBER, "G",
     "Mitsunaga-Nayar: the inverse response's log-log slope over codes "
     "0.1-0.9 (the exponent no bracket fixes)",
     NULL, NULL},
    {"--min-frame-samples", CLI_INTEGER, "N",
     "Mitsunaga-Nayar: frames with fewer usable sampled "
     "pixels are left out",
     NULL, NULL},
    CLI_FLAGS_END};

static const cli_flag_spec k_calibrate_flags[] = {
    {"-o", CLI_TEXT, "PROFILE.json", "the camera profile to write (its response section)", NULL,
     NULL},
    CLI_FLAGS_INCLUDE(k_bracket_flags),
    CLI_FLAGS_INCLUDE(cli_json_flag),
    CLI_FLAGS_END};

static const cli_flag_spec k_merge_flags[] = {
    {"-o", CLI_TEXT, "OUT.exr", "the linear float EXR to write", NULL, NULL},
    {"--response", CLI_TEXT, "PROFILE.json",
     "the inverse response (a camera profile); without "
     "it, recovered from the frames",
     NULL, NULL},
    CLI_FLAGS_INCLUDE(k_bracket_flags),
    CLI_FLAGS_INCLUDE(cli_image_save_flags),
    CLI_FLAGS_INCLUDE(cli_json_flag),
    CLI_FLAGS_END};

static const cli_command k_calibrate = {
    "calibrate-response",
    "calibrate-response FRAME1 FRAME2 ... -o PROFILE.json [--exposure-times T1,T2,..] [flags]",
    k_calibrate_flags,
    "Frames: 8-bit PNG/JPEG of one moment at several exposures, one size. Without\n"
    "--exposure-times: Mitsunaga-Nayar recovers the inverse response and the exposure ratios;\n"
    "frames with too few usable pixels are left out (exposure null). A bracket fixes the response\n"
    "only up to an exponent; --gamma sets it.\n",
    tools_defaults};

static const cli_command k_merge = {
    "merge-hdr",
    "merge-hdr FRAME1 [FRAME2 ...] -o OUT.exr [--response PROFILE.json] [--exposure-times "
    "T1,T2,..] [flags]",
    k_merge_flags,
    "A weighted merge (clipped and near-black codes weigh 0) in the scale of the longest\n"
    "exposure; a pixel channel no frame measured is NaN. With --response and no times, the\n"
    "exposures are estimated from the frames; one frame alone is linearised.\n",
    tools_defaults};

typedef struct bracket {
  int count;
  const char* paths[AERIAL_TOOLS_MAX_FRAMES];
  aerial_image* images[AERIAL_TOOLS_MAX_FRAMES];
  aerial_tools_frame frames[AERIAL_TOOLS_MAX_FRAMES];
  aerial_image* mask_image;
  unsigned char* mask;
  double times[AERIAL_TOOLS_MAX_FRAMES];
  aerial_tools_response_options options;
} bracket;

static void bracket_free(bracket* b) {
  int i;
  for (i = 0; i < b->count; ++i) aerial_image_destroy(b->images[i]);
  aerial_image_destroy(b->mask_image);
  free(b->mask);
}

/* The positionals: every argument that is neither a flag of spec nor a flag's value. */
static int collect_frames(const char* cmd, const cli_command* spec, int argc, char** argv,
                          bracket* b) {
  int i;
  for (i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (a[0] == '-' && a[1] != '\0') {
      char name[64];
      const char* eq = strchr(a, '=');
      const cli_flag_spec* f;
      size_t n = eq ? (size_t)(eq - a) : strlen(a);
      if (n >= sizeof name) continue;
      memcpy(name, a, n);
      name[n] = '\0';
      f = cli_find_flag(spec, name);
      if (f && f->kind != CLI_SWITCH && !eq) ++i;
      continue;
    }
    if (b->count >= AERIAL_TOOLS_MAX_FRAMES)
      return cli_usage_error(cmd, "more than %d frames", AERIAL_TOOLS_MAX_FRAMES);
    b->paths[b->count++] = a;
  }
  return 0;
}

static int load_bracket(const char* cmd, const cli_command* spec, int argc, char** argv,
                        int min_frames, bracket* b) {
  int i, rc, v;
  double g;
  const char *method, *times, *mask;
  aerial_status s;
  aerial_tools_response_options_defaults(&b->options);
  if ((rc = collect_frames(cmd, spec, argc, argv, b))) return rc;
  if (b->count < min_frames)
    return cli_usage_error(cmd, "%d frame(s) given: at least %d needed (FRAME1 FRAME2 ...)",
                           b->count, min_frames);
  {
    int n = b->count;
    b->count = 0;
    for (i = 0; i < n; ++i) {
      aerial_image_view view;
      if ((s = cli_image_load(NULL, b->paths[i], &b->images[i], &view)) != AERIAL_OK)
        return cli_status_error(cmd, s);
      b->count = i + 1;
      if (view.format != AERIAL_PIXEL_FORMAT_RGB8 && view.format != AERIAL_PIXEL_FORMAT_RGBA8)
        return cli_usage_error(cmd, "'%s': not an 8-bit frame (a bracket is PNG or JPEG)",
                               b->paths[i]);
      b->frames[i].data = (const uint8_t*)view.data;
      b->frames[i].width = view.width;
      b->frames[i].height = view.height;
      b->frames[i].stride_bytes = view.stride_bytes;
      b->frames[i].channels = view.format == AERIAL_PIXEL_FORMAT_RGB8 ? 3 : 4;
    }
  }
  if ((rc = cli_int(cmd, argc, argv, "--dark-code", 0, &b->options.dark_code))) return rc;
  if ((rc = cli_int(cmd, argc, argv, "--clip-code", 0, &b->options.clip_code))) return rc;
  if ((rc = cli_int(cmd, argc, argv, "--degree", 0, &b->options.degree))) return rc;
  v = (int)b->options.sample_count;
  if ((rc = cli_int(cmd, argc, argv, "--samples", 0, &v))) return rc;
  b->options.sample_count = v;
  v = (int)b->options.seed;
  if ((rc = cli_int(cmd, argc, argv, "--seed", 0, &v))) return rc;
  if (v < 0) return cli_usage_error(cmd, "--seed %d: must be non-negative", v);
  b->options.seed = (uint64_t)v;
  v = (int)b->options.min_frame_samples;
  if ((rc = cli_int(cmd, argc, argv, "--min-frame-samples", 0, &v))) return rc;
  b->options.min_frame_samples = v;
  g = b->options.reference_gamma;
  if ((rc = cli_double(cmd, argc, argv, "--gamma", 0, &g))) return rc;
  b->options.reference_gamma = g;
  times = cli_flag(argc, argv, "--exposure-times");
  if (times) {
    int n = 0;
    if ((rc = cli_double_list(cmd, "--exposure-times", times, b->times, AERIAL_TOOLS_MAX_FRAMES,
                              &n)))
      return rc;
    if (n != b->count)
      return cli_usage_error(cmd, "--exposure-times: %d times for %d frames", n, b->count);
    for (i = 0; i < n; ++i)
      if (!(b->times[i] > 0))
        return cli_usage_error(cmd, "--exposure-times: time %d is %g: must be positive", i + 1,
                               b->times[i]);
    b->options.exposure_times_s = b->times;
    b->options.method = AERIAL_TOOLS_RESPONSE_DEBEVEC;
  }
  method = cli_flag(argc, argv, "--method");
  if (method) {
    if (strcmp(method, "mitsunaga-nayar") == 0)
      b->options.method = AERIAL_TOOLS_RESPONSE_MITSUNAGA_NAYAR;
    else if (strcmp(method, "debevec") == 0)
      b->options.method = AERIAL_TOOLS_RESPONSE_DEBEVEC;
    else if (strcmp(method, "robertson") == 0)
      b->options.method = AERIAL_TOOLS_RESPONSE_ROBERTSON;
    else
      return cli_usage_error(cmd, "--method '%s': expected mitsunaga-nayar, debevec or robertson",
                             method);
    if (b->options.method != AERIAL_TOOLS_RESPONSE_MITSUNAGA_NAYAR && !times)
      return cli_usage_error(cmd, "--method %s needs --exposure-times", method);
    if (b->options.method == AERIAL_TOOLS_RESPONSE_MITSUNAGA_NAYAR && times)
      return cli_usage_error(cmd,
                             "--method mitsunaga-nayar recovers the exposure ratios: drop "
                             "--exposure-times or use debevec or robertson");
  }
  mask = cli_flag(argc, argv, "--mask");
  if (mask) {
    aerial_image_view mv;
    int32_t x, y, bpp;
    if ((s = cli_image_load(NULL, mask, &b->mask_image, &mv)) != AERIAL_OK)
      return cli_status_error(cmd, s);
    if (mv.width != b->frames[0].width || mv.height != b->frames[0].height)
      return cli_usage_error(cmd, "--mask '%s' is %dx%d, the frames %dx%d", mask, mv.width,
                             mv.height, b->frames[0].width, b->frames[0].height);
    bpp = aerial_pixel_format_bytes(mv.format);
    b->mask = (unsigned char*)malloc((size_t)mv.width * (size_t)mv.height);
    if (!b->mask) return cli_usage_error(cmd, "--mask: out of memory");
    for (y = 0; y < mv.height; ++y)
      for (x = 0; x < mv.width; ++x) {
        const unsigned char* px = (const unsigned char*)mv.data + y * mv.stride_bytes + x * bpp;
        int on;
        if (mv.format == AERIAL_PIXEL_FORMAT_RGB32F || mv.format == AERIAL_PIXEL_FORMAT_RGBA32F ||
            mv.format == AERIAL_PIXEL_FORMAT_R32F) {
          float f;
          memcpy(&f, px, sizeof f);
          on = f != 0.0f;
        } else {
          on = px[0] != 0;
        }
        b->mask[(size_t)y * (size_t)mv.width + (size_t)x] = (unsigned char)on;
      }
    b->options.mask = b->mask;
  }
  return 0;
}

static int tools_error(const char* cmd, int32_t status, const char* message) {
  fprintf(stderr, "aerial %s: %s: %s\n", cmd,
          status == AERIAL_TOOLS_ERROR_INVALID_ARGUMENT ? "invalid argument"
          : status == AERIAL_TOOLS_ERROR_NO_DATA        ? "no data"
                                                        : "failure",
          message);
  return status == AERIAL_TOOLS_ERROR_FAILURE ? CLI_EXIT_FAILURE : CLI_EXIT_USAGE;
}

static const char* method_name(int32_t m) {
  return m == AERIAL_TOOLS_RESPONSE_DEBEVEC     ? "debevec"
         : m == AERIAL_TOOLS_RESPONSE_ROBERTSON ? "robertson"
                                                : "mitsunaga-nayar";
}

/* The "pairs" and "frames" arrays of calibrate-response and merge-hdr --json. */
static void json_bracket(cli_json* j, const bracket* b, const aerial_tools_pair* pairs,
                         int64_t pair_count, const double* exposure, const double* usable,
                         const double* saturated) {
  int i;
  json_begin_array(j, "pairs");
  for (i = 0; i < (int)pair_count; ++i) {
    double fr[2];
    fr[0] = (double)pairs[i].shorter;
    fr[1] = (double)pairs[i].longer;
    json_begin_object(j, NULL);
    json_numbers(j, "frames", fr, 2);
    json_int(j, "pixels", pairs[i].pixels);
    json_number(j, "ratio", pairs[i].ratio);
    json_number(j, "spread", pairs[i].spread);
    json_number(j, "spread_srgb", pairs[i].spread_srgb);
    json_end_object(j);
  }
  json_end_array(j);
  json_begin_array(j, "frames");
  for (i = 0; i < b->count; ++i) {
    json_begin_object(j, NULL);
    json_string(j, "file", b->paths[i]);
    json_number(j, "exposure", exposure[i]);
    json_number(j, "usable_fraction", usable[i]);
    json_number(j, "saturated_fraction", saturated[i]);
    json_end_object(j);
  }
  json_end_array(j);
}

int cmd_calibrate_response(int argc, char** argv) {
  const char* cmd = "calibrate-response";
  bracket b;
  aerial_tools_response_result r;
  double exposure[AERIAL_TOOLS_MAX_FRAMES], usable[AERIAL_TOOLS_MAX_FRAMES],
      saturated[AERIAL_TOOLS_MAX_FRAMES];
  char message[1024];
  const char* out;
  int rc, i;
  int32_t st;
  if ((rc = cli_begin(&k_calibrate, argc, argv)) != CLI_CONTINUE) return rc;
  memset(&b, 0, sizeof b);
  out = cli_flag(argc, argv, "-o");
  if (!out) return cli_usage_error(cmd, "-o PROFILE.json is required");
  if ((rc = load_bracket(cmd, &k_calibrate, argc, argv, 2, &b))) goto done;
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  st = aerial_tools_response_calibrate(b.frames, b.count, &b.options, &r, exposure, usable,
                                       saturated, message, sizeof message);
  if (st != AERIAL_TOOLS_OK) {
    rc = tools_error(cmd, st, message);
    goto done;
  }
  if ((rc = response_profile_write(cmd, out,
                                   (const double(*)[AERIAL_TOOLS_RESPONSE_CODES])r.inverse)))
    goto done;
  if (cli_has(argc, argv, "--json")) {
    cli_json j = {0, {0}};
    json_begin_object(&j, NULL);
    json_string(&j, "file", out);
    json_string(&j, "method", method_name(b.options.method));
    json_int(&j, "frames_used", r.frames_used);
    json_int(&j, "iterations", r.iterations);
    json_number(&j, "residual_log_rms", r.residual_log_rms);
    json_number(&j, "reference_gamma",
                b.options.method == AERIAL_TOOLS_RESPONSE_MITSUNAGA_NAYAR
                    ? b.options.reference_gamma
                    : NAN);
    json_number(&j, "exponent", r.exponent);
    json_int(&j, "degree", r.degree);
    json_numbers(&j, "exposure_ratios", exposure, b.count);
    json_bracket(&j, &b, r.pairs, r.pair_count, exposure, usable, saturated);
    json_end_object(&j);
    json_finish(&j);
  } else {
    printf("%s: response of %d of %d frames (%s), written to %s\n", cmd, (int)r.frames_used,
           b.count, method_name(b.options.method), out);
    for (i = 0; i < (int)r.pair_count; ++i)
      printf("  frames %d -> %d: ratio %.4g over %lld pixels, spread %.4f (sRGB decode %.4f)\n",
             (int)r.pairs[i].shorter, (int)r.pairs[i].longer, r.pairs[i].ratio,
             (long long)r.pairs[i].pixels, r.pairs[i].spread, r.pairs[i].spread_srgb);
    for (i = 0; i < b.count; ++i) {
      if (isnan(exposure[i]))
        printf("  %-40s left out    usable %5.1f%%  saturated %5.1f%%\n", b.paths[i],
               100 * usable[i], 100 * saturated[i]);
      else
        printf("  %-40s exposure %.6g  usable %5.1f%%  saturated %5.1f%%\n", b.paths[i],
               exposure[i], 100 * usable[i], 100 * saturated[i]);
    }
  }
done:
  bracket_free(&b);
  return rc;
}

int cmd_merge_hdr(int argc, char** argv) {
  const char* cmd = "merge-hdr";
  bracket b;
  double inverse[3][AERIAL_TOOLS_RESPONSE_CODES];
  double exposure[AERIAL_TOOLS_MAX_FRAMES];
  char message[1024];
  const char *out, *profile;
  float* pixels = NULL;
  aerial_image* image = NULL;
  aerial_image_view view;
  aerial_image_save_options save;
  int64_t unmeasured = 0;
  int rc, i, y;
  int32_t st;
  aerial_status s;
  if ((rc = cli_begin(&k_merge, argc, argv)) != CLI_CONTINUE) return rc;
  memset(&b, 0, sizeof b);
  out = cli_flag(argc, argv, "-o");
  if (!out) return cli_usage_error(cmd, "-o OUT.exr is required");
  if ((rc = cli_parse_image_save(cmd, argc, argv, &save))) return rc;
  profile = cli_flag(argc, argv, "--response");
  if ((rc = load_bracket(cmd, &k_merge, argc, argv, profile ? 1 : 2, &b))) goto done;
  if (profile) {
    if ((rc = response_profile_read(cmd, profile, inverse))) goto done;
    if (b.options.exposure_times_s) {
      double top = 0;
      for (i = 0; i < b.count; ++i) top = b.times[i] > top ? b.times[i] : top;
      for (i = 0; i < b.count; ++i) exposure[i] = b.times[i] / top;
    } else {
      st = aerial_tools_exposure_estimate(b.frames, b.count,
                                          (const double(*)[AERIAL_TOOLS_RESPONSE_CODES])inverse,
                                          &b.options, exposure, message, sizeof message);
      if (st != AERIAL_TOOLS_OK) {
        rc = tools_error(cmd, st, message);
        goto done;
      }
    }
  } else {
    aerial_tools_response_result r;
    memset(&r, 0, sizeof r);
    r.struct_size = sizeof r;
    st = aerial_tools_response_calibrate(b.frames, b.count, &b.options, &r, exposure, NULL, NULL,
                                         message, sizeof message);
    if (st != AERIAL_TOOLS_OK) {
      rc = tools_error(cmd, st, message);
      goto done;
    }
    memcpy(inverse, r.inverse, sizeof inverse);
  }
  pixels =
      (float*)malloc(sizeof(float) * 3 * (size_t)b.frames[0].width * (size_t)b.frames[0].height);
  if (!pixels) {
    rc = cli_usage_error(cmd, "out of memory for a %dx%d image", b.frames[0].width,
                         b.frames[0].height);
    goto done;
  }
  st = aerial_tools_hdr_merge(
      b.frames, b.count, (const double(*)[AERIAL_TOOLS_RESPONSE_CODES])inverse, exposure,
      b.options.dark_code, b.options.clip_code, pixels, &unmeasured, message, sizeof message);
  if (st != AERIAL_TOOLS_OK) {
    rc = tools_error(cmd, st, message);
    goto done;
  }
  if ((s = cli_image_create(b.frames[0].width, b.frames[0].height, AERIAL_PIXEL_FORMAT_RGB32F,
                            AERIAL_TRANSFER_FUNCTION_LINEAR, &image, &view)) != AERIAL_OK) {
    rc = cli_status_error(cmd, s);
    goto done;
  }
  for (y = 0; y < view.height; ++y)
    memcpy((unsigned char*)view.data + y * view.stride_bytes,
           pixels + (size_t)y * 3 * (size_t)view.width, sizeof(float) * 3 * (size_t)view.width);
  if ((s = aerial_image_save(out, &view, &save)) != AERIAL_OK) {
    rc = cli_status_error(cmd, s);
    goto done;
  }
  if (cli_has(argc, argv, "--json")) {
    cli_json j = {0, {0}};
    aerial_tools_pair pairs[AERIAL_TOOLS_MAX_FRAMES - 1];
    int64_t pair_count = 0;
    double usable[AERIAL_TOOLS_MAX_FRAMES], saturated[AERIAL_TOOLS_MAX_FRAMES];
    st = aerial_tools_bracket_report(
        b.frames, b.count, (const double(*)[AERIAL_TOOLS_RESPONSE_CODES])inverse, exposure,
        b.options.dark_code, b.options.clip_code, b.mask, b.options.min_frame_samples, pairs,
        &pair_count, usable, saturated, message, sizeof message);
    if (st != AERIAL_TOOLS_OK) {
      rc = tools_error(cmd, st, message);
      goto done;
    }
    json_begin_object(&j, NULL);
    json_string(&j, "file", out);
    json_int(&j, "width", view.width);
    json_int(&j, "height", view.height);
    json_int(&j, "frames", b.count);
    json_string(&j, "response", profile ? profile : method_name(b.options.method));
    json_numbers(&j, "exposure_ratios", exposure, b.count);
    json_int(&j, "unmeasured", unmeasured);
    json_bracket(&j, &b, pairs, pair_count, exposure, usable, saturated);
    json_end_object(&j);
    json_finish(&j);
  } else {
    printf(
        "%s: %d frame(s) merged into %s (%dx%d linear float); %lld pixel channels unmeasured "
        "(NaN)\n",
        cmd, b.count, out, view.width, view.height, (long long)unmeasured);
  }
done:
  free(pixels);
  aerial_image_destroy(image);
  bracket_free(&b);
  return rc;
}
