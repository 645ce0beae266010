/* struct_size in both directions, as a program built against another aerial.h sees it
 * (docs/conventions.md "struct_size"):
 *  - an older (smaller) struct: input fields beyond its size read as their defaults, output fields
 *    beyond it are not written. The older structs here are test-local copies of the 1.0 prefixes
 *    the header marks with "--- appended ... ---";
 *  - a newer (larger) struct: refused with AERIAL_ERROR_INVALID_ARGUMENT and a message naming the
 *    struct, both sizes and the library's version, nothing written. The "grown copy" is a
 *    test-local aerial_estimate_result with one field appended, passed with its own size;
 *  - aerial_tracker_result no longer embeds a growable struct: its layout is the frozen 1.0 one
 *    below (offsets on LP64), so a grown aerial_estimate_result cannot move it. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "aerial/aerial.h"

static int g_failures;
#define CHECK(cond, ...)                                         \
  do {                                                           \
    if (!(cond)) {                                               \
      ++g_failures;                                              \
      fprintf(stderr, "%s:%d: %s: ", __FILE__, __LINE__, #cond); \
      fprintf(stderr, __VA_ARGS__);                              \
      fprintf(stderr, "\n");                                     \
    }                                                            \
  } while (0)

/* The 1.0 prefixes of structs with appended fields, as an older header declared them. */
typedef struct old_context_options {
  uint32_t struct_size;
  double wavelength_step_nm;
  int32_t thread_count;
} old_context_options;

typedef struct old_lut_desc {
  uint32_t struct_size;
  int32_t layout, width, height, texel_format;
  double max_distance_m, turbidity_min, turbidity_max, elevation_min_rad, elevation_max_rad;
} old_lut_desc;

/* aerial_sky_render_desc before the sky models (48 bytes on LP64). */
typedef struct old_sky_render_desc {
  uint32_t struct_size;
  double turbidity;
  aerial_direction sun;
  double exposure;
  const aerial_projection* projection;
} old_sky_render_desc;

/* aerial_estimate_options before the sky models: up to and including sky_mask (136 on LP64; 120
 * falls inside luminance_weights, below the first version, and stays refused). */
typedef struct old_estimate_options {
  uint32_t struct_size;
  int64_t sample_count;
  uint64_t seed;
  int32_t robust_mode;
  int64_t ransac_iterations;
  double ransac_threshold;
  int32_t refine_sun;
  double min_elevation_rad, sun_exclusion_rad, saturation_level, dark_level;
  double turbidity_min, turbidity_max;
  double luminance_weights[3];
  const aerial_image_view* sky_mask;
} old_estimate_options;

/* aerial_estimate_result as a newer header might grow it. */
typedef struct grown_estimate_result {
  aerial_estimate_result v1_0;
  double appended_in_a_later_version;
} grown_estimate_result;

/* A rendered sky to estimate from. */
enum { SKY = 64 };
static float g_sky[SKY * SKY * 3];
static aerial_image_view g_view;
static aerial_projection g_proj;
static aerial_direction g_sun;

static int make_sky(void) {
  aerial_sky_render_desc d;
  g_view.data = g_sky;
  g_view.width = g_view.height = SKY;
  g_view.stride_bytes = SKY * 3 * (int64_t)sizeof(float);
  g_view.format = AERIAL_PIXEL_FORMAT_RGB32F;
  g_view.transfer = AERIAL_TRANSFER_FUNCTION_LINEAR;
  aerial_projection_defaults(&g_proj);
  g_proj.width = g_proj.height = SKY;
  g_sun.zenith_rad = 0.7;
  g_sun.azimuth_rad = 2.3;
  aerial_sky_render_desc_defaults(&d);
  d.turbidity = 3.0;
  d.sun = g_sun;
  return aerial_sky_render(&d, &g_view, NULL) == AERIAL_OK;
}

static int refused_as_newer(aerial_status s, const char* struct_name, size_t got, size_t lib) {
  char want[256];
  const char* msg = aerial_last_error();
  snprintf(want, sizeof want, "%s.struct_size = %zu is larger than this library's %zu", struct_name,
           got, lib);
  if (s != AERIAL_ERROR_INVALID_ARGUMENT || !strstr(msg, want) ||
      !strstr(msg, "AERIAL_VERSION " AERIAL_VERSION_STRING) || !strstr(msg, "newer aerial.h")) {
    fprintf(stderr, "status %d, message '%s', expected '%s...'\n", (int)s, msg, want);
    return 0;
  }
  return 1;
}

static void older_inputs_read_defaults(void) {
  old_context_options o;
  aerial_context* ctx = NULL;
  int64_t limit = -1;
  old_lut_desc d;
  aerial_lut_desc full;
  double u = 0, v_old = 0, v_full = 0;
  /* context options without max_image_pixels: the default limit */
  memset(&o, 0, sizeof o);
  o.struct_size = (uint32_t)sizeof o;
  o.wavelength_step_nm = 10.0;
  o.thread_count = 1;
  CHECK(sizeof o < sizeof(aerial_context_options), "the old prefix is shorter");
  CHECK(aerial_context_create((const aerial_context_options*)&o, &ctx) == AERIAL_OK, "%s",
        aerial_last_error());
  CHECK(aerial_context_max_image_pixels(ctx, &limit) == AERIAL_OK &&
            limit == AERIAL_DEFAULT_MAX_IMAGE_PIXELS,
        "limit %lld", (long long)limit);
  aerial_context_destroy(ctx);
  /* a LUT descriptor without row_order: top-down, the default (v of T_min is near 0) */
  aerial_lut_desc_defaults(&full);
  full.layout = AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY;
  memcpy(&d, &full, sizeof d);
  d.struct_size = (uint32_t)sizeof d;
  CHECK(offsetof(aerial_lut_desc, row_order) == sizeof d, "row_order follows the old prefix");
  CHECK(aerial_lut_params_to_uv((const aerial_lut_desc*)&d, 1000.0, full.turbidity_min, &u,
                                &v_old) == AERIAL_OK,
        "%s", aerial_last_error());
  full.row_order = AERIAL_LUT_ROW_ORDER_TOP_DOWN;
  CHECK(aerial_lut_params_to_uv(&full, 1000.0, full.turbidity_min, &u, &v_full) == AERIAL_OK, "%s",
        aerial_last_error());
  CHECK(v_old == v_full && v_old < 0.5, "old v %g, top-down v %g", v_old, v_full);
}

/* The sky-model versions' older sizes (their sizeof before the sky models) are accepted and read
 * as the older struct: the appended fields at their defaults (Preetham). */
static void older_sky_model_structs_accepted(void) {
  old_sky_render_desc d;
  aerial_sky_render_desc full;
  old_estimate_options o;
  aerial_estimate_options o_full;
  aerial_estimate_result r_old, r_full;
  static float a[SKY * SKY * 3], b[SKY * SKY * 3];
  aerial_image_view va = g_view, vb = g_view;
  double lmax_old = 0, lmax_full = 0;
  aerial_status s;
  va.data = a;
  vb.data = b;
  CHECK(offsetof(aerial_sky_render_desc, sky_model) == sizeof d,
        "sky_model follows the old prefix");
  CHECK(offsetof(aerial_estimate_options, sky_model) == sizeof o,
        "sky_model follows the old options prefix");
  if (sizeof(void*) == 8) {
    CHECK(sizeof d == 48, "old sky render desc %zu bytes", sizeof d);
    CHECK(sizeof o == 136, "old estimate options %zu bytes", sizeof o);
  }
  aerial_sky_render_desc_defaults(&full);
  full.turbidity = 3.0;
  full.sun = g_sun;
  memcpy(&d, &full, sizeof d);
  d.struct_size = (uint32_t)sizeof d;
  s = aerial_sky_render((const aerial_sky_render_desc*)&d, &va, &lmax_old);
  CHECK(s == AERIAL_OK, "aerial_sky_render_desc at its older size %zu: status %d '%s'", sizeof d,
        (int)s, aerial_last_error());
  CHECK(aerial_sky_render(&full, &vb, &lmax_full) == AERIAL_OK, "%s", aerial_last_error());
  CHECK(lmax_old == lmax_full && memcmp(a, b, sizeof a) == 0,
        "older desc renders as the defaults (Preetham): peak %g vs %g", lmax_old, lmax_full);

  aerial_estimate_options_defaults(&o_full);
  memcpy(&o, &o_full, sizeof o);
  o.struct_size = (uint32_t)sizeof o;
  aerial_estimate_result_defaults(&r_old);
  aerial_estimate_result_defaults(&r_full);
  s = aerial_turbidity_estimate(&g_view, &g_proj, g_sun, (const aerial_estimate_options*)&o,
                                &r_old);
  CHECK(s == AERIAL_OK, "aerial_estimate_options at its older size %zu: status %d '%s'", sizeof o,
        (int)s, aerial_last_error());
  CHECK(aerial_turbidity_estimate(&g_view, &g_proj, g_sun, &o_full, &r_full) == AERIAL_OK, "%s",
        aerial_last_error());
  CHECK(r_old.turbidity == r_full.turbidity && r_old.sky_model == AERIAL_SKY_MODEL_PREETHAM,
        "older options estimate as the defaults: T %g vs %g", r_old.turbidity, r_full.turbidity);
  /* below the first version (one byte short; 120, inside luminance_weights): refused, naming the
   * field and the accepted range */
  {
    const uint32_t short_sizes[2] = {(uint32_t)sizeof o - 1, 120};
    char want[160];
    int i;
    snprintf(want, sizeof want, "expected %zu (the first version's) to %zu", sizeof o,
             sizeof(aerial_estimate_options));
    for (i = 0; i < 2; ++i) {
      o.struct_size = short_sizes[i];
      s = aerial_turbidity_estimate(&g_view, &g_proj, g_sun, (const aerial_estimate_options*)&o,
                                    &r_old);
      CHECK(s == AERIAL_ERROR_INVALID_ARGUMENT &&
                strstr(aerial_last_error(), "options->struct_size") &&
                strstr(aerial_last_error(), want),
            "struct_size %u below the first version: status %d '%s'", short_sizes[i], (int)s,
            aerial_last_error());
    }
  }
}

static void older_outputs_not_written_beyond(void) {
  /* an estimate result cut after airlight_rgb (before the sky-model fields): they stay as the
   * caller left them, the fields inside are written */
  unsigned char buf[sizeof(aerial_estimate_result) + 16];
  aerial_estimate_result r;
  const size_t cut = offsetof(aerial_estimate_result, sky_model);
  size_t i;
  uint32_t size = (uint32_t)cut;
  memset(buf, 0xA5, sizeof buf);
  memcpy(buf, &size, sizeof size);
  CHECK(aerial_turbidity_estimate(&g_view, &g_proj, g_sun, NULL, (aerial_estimate_result*)buf) ==
            AERIAL_OK,
        "%s", aerial_last_error());
  memcpy(&r, buf, sizeof r);
  CHECK(r.struct_size == cut, "struct_size kept: %u", r.struct_size);
  CHECK(fabs(r.turbidity - 3.0) < 0.05, "T %g written", r.turbidity);
  for (i = cut; i < sizeof buf; ++i)
    if (buf[i] != 0xA5) {
      CHECK(0, "byte %zu beyond the older size written", i);
      break;
    }
}

static void older_tracker_result_not_written_beyond(void) {
  /* a 1.0 tracker result (up to airlight_rgb): accepted, written up to its end, not past it */
  unsigned char buf[sizeof(aerial_tracker_result) + 16];
  aerial_tracker_result r;
  const size_t v1_0 = offsetof(aerial_tracker_result, measurement_held);
  uint32_t size = (uint32_t)v1_0;
  aerial_context* ctx = NULL;
  aerial_tracker* tr = NULL;
  size_t i;
  memset(buf, 0xA5, sizeof buf);
  memcpy(buf, &size, sizeof size);
  aerial_context_create(NULL, &ctx);
  aerial_tracker_create(ctx, NULL, &tr);
  CHECK(aerial_tracker_update(tr, &g_view, &g_proj, g_sun, 0.0, NULL, (aerial_tracker_result*)buf,
                              NULL) == AERIAL_OK,
        "%s", aerial_last_error());
  memcpy(&r, buf, sizeof r);
  CHECK(r.struct_size == v1_0, "struct_size kept: %u", r.struct_size);
  CHECK(r.estimated == 1 && fabs(r.turbidity - 3.0) < 0.05, "T %g written", r.turbidity);
  for (i = v1_0; i < sizeof buf; ++i)
    if (buf[i] != 0xA5) {
      CHECK(0, "tracker result: byte %zu beyond the 1.0 size written", i);
      break;
    }
  aerial_tracker_destroy(tr);
  aerial_context_destroy(ctx);
}

static void newer_structs_refused(void) {
  grown_estimate_result g;
  unsigned char before[sizeof g];
  aerial_estimate_options o;
  aerial_status s;
  /* the grown copy, passed with its own (larger) size */
  memset(&g, 0x5A, sizeof g);
  g.v1_0.struct_size = (uint32_t)sizeof g;
  memcpy(before, &g, sizeof g);
  CHECK(sizeof g > sizeof(aerial_estimate_result), "the copy is larger");
  s = aerial_turbidity_estimate(&g_view, &g_proj, g_sun, NULL, &g.v1_0);
  CHECK(refused_as_newer(s, "aerial_estimate_result", sizeof g, sizeof(aerial_estimate_result)),
        "grown estimate result");
  CHECK(memcmp(before, &g, sizeof g) == 0, "nothing written");
  /* the same through the tracker (its estimate argument) */
  {
    aerial_context* ctx = NULL;
    aerial_tracker* tr = NULL;
    aerial_tracker_result r;
    unsigned char rbefore[sizeof r];
    aerial_context_create(NULL, &ctx);
    aerial_tracker_create(ctx, NULL, &tr);
    aerial_tracker_result_defaults(&r);
    memcpy(rbefore, &r, sizeof r);
    s = aerial_tracker_update(tr, &g_view, &g_proj, g_sun, 0.0, NULL, &r, &g.v1_0);
    CHECK(refused_as_newer(s, "aerial_estimate_result", sizeof g, sizeof(aerial_estimate_result)),
          "grown estimate through the tracker");
    CHECK(memcmp(before, &g, sizeof g) == 0, "estimate not written");
    CHECK(memcmp(rbefore, &r, sizeof r) == 0, "tracker result not written");
    aerial_tracker_destroy(tr);
    aerial_context_destroy(ctx);
  }
  /* a larger input struct: refused, not read past */
  aerial_estimate_options_defaults(&o);
  o.struct_size = (uint32_t)sizeof o + 8;
  aerial_estimate_result_defaults(&g.v1_0);
  s = aerial_turbidity_estimate(&g_view, &g_proj, g_sun, &o, &g.v1_0);
  CHECK(refused_as_newer(s, "aerial_estimate_options", sizeof o + 8, sizeof o), "larger options");
  /* zero and below the minimum name the field */
  g.v1_0.struct_size = 0;
  s = aerial_turbidity_estimate(&g_view, &g_proj, g_sun, NULL, &g.v1_0);
  CHECK(
      s == AERIAL_ERROR_INVALID_ARGUMENT && strstr(aerial_last_error(), "result->struct_size = 0"),
      "%s", aerial_last_error());
}

static void tracker_result_layout_is_frozen(void) {
  /* offsetof values of aerial_tracker_result 1.0 (LP64) */
  static const struct {
    const char* name;
    size_t offset, want;
  } f[] = {{"struct_size", offsetof(aerial_tracker_result, struct_size), 0},
           {"turbidity", offsetof(aerial_tracker_result, turbidity), 8},
           {"turbidity_sigma", offsetof(aerial_tracker_result, turbidity_sigma), 16},
           {"estimated", offsetof(aerial_tracker_result, estimated), 24},
           {"sky_changed", offsetof(aerial_tracker_result, sky_changed), 28},
           {"lut_rebuilt", offsetof(aerial_tracker_result, lut_rebuilt), 32},
           {"lut_turbidity", offsetof(aerial_tracker_result, lut_turbidity), 40},
           {"attenuation_turbidity", offsetof(aerial_tracker_result, attenuation_turbidity), 48},
           {"attenuation_turbidity_sigma",
            offsetof(aerial_tracker_result, attenuation_turbidity_sigma), 56},
           {"sky_model", offsetof(aerial_tracker_result, sky_model), 64},
           {"airlight_valid", offsetof(aerial_tracker_result, airlight_valid), 68},
           {"airlight_rgb", offsetof(aerial_tracker_result, airlight_rgb), 72},
           /* appended after 1.0 */
           {"measurement_held", offsetof(aerial_tracker_result, measurement_held), 96},
           {"filter_restarted", offsetof(aerial_tracker_result, filter_restarted), 100},
           {"(sizeof)", sizeof(aerial_tracker_result), 104}};
  size_t i;
  if (sizeof(void*) != 8) {
    printf("tracker result layout: frozen offsets are LP64's; not checked on this target\n");
    return;
  }
  for (i = 0; i < sizeof f / sizeof f[0]; ++i)
    CHECK(f[i].offset == f[i].want, "aerial_tracker_result.%s at %zu, frozen at %zu", f[i].name,
          f[i].offset, f[i].want);
}

int main(void) {
  if (!make_sky()) {
    fprintf(stderr, "set-up: %s\n", aerial_last_error());
    return 1;
  }
  older_inputs_read_defaults();
  older_sky_model_structs_accepted();
  older_outputs_not_written_beyond();
  older_tracker_result_not_written_beyond();
  newer_structs_refused();
  tracker_result_layout_is_frozen();
  printf("%s\n", g_failures ? "FAILED" : "struct_size both directions: ok");
  return g_failures ? 1 : 0;
}
