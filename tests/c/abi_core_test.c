/* C99 test of the core C ABI: versions, status names, and bad input → status + message naming the
 * argument (never a crash or NaN). Built with -std=c99 -Wall -Wextra -Werror -pedantic. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aerial/aerial.h"

static int g_failures = 0;
static int g_checks = 0;

#define CHECK(cond)                                                            \
  do {                                                                         \
    ++g_checks;                                                                \
    if (!(cond)) {                                                             \
      ++g_failures;                                                            \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
    }                                                                          \
  } while (0)

/* The call failed with `status` and the message mentions `word`. */
#define EXPECT_ERROR(call, status, word)                                                          \
  do {                                                                                            \
    aerial_status s_ = (call);                                                                    \
    ++g_checks;                                                                                   \
    if (s_ != (status) || strstr(aerial_last_error(), (word)) == NULL) {                          \
      ++g_failures;                                                                               \
      fprintf(stderr, "%s:%d: %s -> %s '%s' (expected %s mentioning '%s')\n", __FILE__, __LINE__, \
              #call, aerial_status_name(s_), aerial_last_error(), aerial_status_name(status),     \
              word);                                                                              \
    }                                                                                             \
  } while (0)

static void test_versions(void) {
  CHECK(aerial_abi_version() == AERIAL_ABI_VERSION);
  CHECK(strcmp(aerial_version_string(), AERIAL_VERSION_STRING) == 0);
  CHECK(strcmp(aerial_status_name(AERIAL_OK), "AERIAL_OK") == 0);
  CHECK(strcmp(aerial_status_name(AERIAL_ERROR_OUT_OF_DOMAIN), "AERIAL_ERROR_OUT_OF_DOMAIN") == 0);
  CHECK(strcmp(aerial_status_name(AERIAL_ERROR_BUSY), "AERIAL_ERROR_BUSY") == 0);
  CHECK(aerial_status_name(999) == NULL);
  CHECK(aerial_status_name(-1) == NULL);
  {
    int32_t st = -1;
    CHECK(aerial_status_from_name("AERIAL_ERROR_BUSY", &st) == AERIAL_OK && st == 12);
    CHECK(aerial_status_from_name("AERIAL_BUSY", &st) == AERIAL_ERROR_NOT_FOUND);
  }
  CHECK(aerial_version_number() == AERIAL_VERSION_NUMBER);
  CHECK(AERIAL_VERSION_NUMBER ==
        AERIAL_VERSION_MAJOR * 10000 + AERIAL_VERSION_MINOR * 100 + AERIAL_VERSION_PATCH);
  CHECK(AERIAL_VERSION_AT_LEAST(1, 0, 0));
  CHECK(AERIAL_VERSION_AT_LEAST(AERIAL_VERSION_MAJOR, AERIAL_VERSION_MINOR, AERIAL_VERSION_PATCH));
  CHECK(!AERIAL_VERSION_AT_LEAST(AERIAL_VERSION_MAJOR, AERIAL_VERSION_MINOR,
                                 AERIAL_VERSION_PATCH + 1));
  CHECK(aerial_scattering_model_name(0) != NULL && aerial_scattering_model_name(9) == NULL);
}

static void test_attenuation_errors(aerial_context* ctx) {
  aerial_atmosphere atm;
  double d[3] = {0.0, 1000.0, 5000.0};
  double g[9];
  int i;
  aerial_atmosphere_defaults(&atm);
  CHECK(aerial_attenuation_compute(ctx, &atm, 0.0, d, 3, g) == AERIAL_OK);
  CHECK(g[0] == 1.0 && g[1] == 1.0 && g[2] == 1.0);
  for (i = 0; i < 9; ++i) CHECK(g[i] >= 0.0 && g[i] <= 1.0);
  EXPECT_ERROR(aerial_attenuation_compute(NULL, &atm, 0.0, d, 3, g), AERIAL_ERROR_INVALID_ARGUMENT,
               "context");
  EXPECT_ERROR(aerial_attenuation_compute(ctx, NULL, 0.0, d, 3, g), AERIAL_ERROR_INVALID_ARGUMENT,
               "atmosphere");
  EXPECT_ERROR(aerial_attenuation_compute(ctx, &atm, 0.0, NULL, 3, g),
               AERIAL_ERROR_INVALID_ARGUMENT, "distance_m");
  EXPECT_ERROR(aerial_attenuation_compute(ctx, &atm, 0.0, d, 3, NULL),
               AERIAL_ERROR_INVALID_ARGUMENT, "gamma_rgb");
  EXPECT_ERROR(aerial_attenuation_compute(ctx, &atm, 0.0, d, -1, g), AERIAL_ERROR_INVALID_ARGUMENT,
               "count");
  EXPECT_ERROR(aerial_attenuation_compute(ctx, &atm, NAN, d, 3, g), AERIAL_ERROR_INVALID_ARGUMENT,
               "elevation_rad");
  d[1] = -1.0;
  EXPECT_ERROR(aerial_attenuation_compute(ctx, &atm, 0.0, d, 3, g), AERIAL_ERROR_INVALID_ARGUMENT,
               "distance_m[1]");
  d[1] = NAN;
  EXPECT_ERROR(aerial_attenuation_compute(ctx, &atm, 0.0, d, 3, g), AERIAL_ERROR_INVALID_ARGUMENT,
               "distance_m[1]");
  d[1] = INFINITY;
  EXPECT_ERROR(aerial_attenuation_compute(ctx, &atm, 0.0, d, 3, g), AERIAL_ERROR_INVALID_ARGUMENT,
               "distance_m[1]");
  d[1] = 1000.0;
  atm.turbidity = 0.9;
  EXPECT_ERROR(aerial_attenuation_compute(ctx, &atm, 0.0, d, 3, g), AERIAL_ERROR_OUT_OF_DOMAIN,
               "turbidity");
  atm.turbidity = NAN;
  EXPECT_ERROR(aerial_attenuation_compute(ctx, &atm, 0.0, d, 3, g), AERIAL_ERROR_INVALID_ARGUMENT,
               "turbidity");
  atm.turbidity = -INFINITY;
  EXPECT_ERROR(aerial_attenuation_compute(ctx, &atm, 0.0, d, 3, g), AERIAL_ERROR_INVALID_ARGUMENT,
               "turbidity");
  atm.turbidity = 2.0;
  atm.scattering_model = 42;
  EXPECT_ERROR(aerial_attenuation_compute(ctx, &atm, 0.0, d, 3, g), AERIAL_ERROR_INVALID_ARGUMENT,
               "model");
  atm.scattering_model = AERIAL_SCATTERING_MODEL_MORALES2014;
  atm.struct_size = 3;
  EXPECT_ERROR(aerial_attenuation_compute(ctx, &atm, 0.0, d, 3, g), AERIAL_ERROR_INVALID_ARGUMENT,
               "struct_size");
  /* the message of the last failure is cleared by the next successful call */
  aerial_atmosphere_defaults(&atm);
  CHECK(aerial_attenuation_compute(ctx, &atm, 0.0, d, 3, g) == AERIAL_OK &&
        aerial_last_error()[0] == '\0');
}

static void test_names(aerial_context* ctx) {
  int32_t m = -1;
  int64_t n = 0, i;
  char buf[8];
  aerial_camera_info info;
  EXPECT_ERROR(aerial_scattering_model_from_name("rayleigh-only", &m), AERIAL_ERROR_NOT_FOUND,
               "rayleigh-only");
  EXPECT_ERROR(aerial_scattering_model_from_name(NULL, &m), AERIAL_ERROR_INVALID_ARGUMENT, "name");
  CHECK(aerial_scattering_model_from_name("zhao", &m) == AERIAL_OK &&
        m == AERIAL_SCATTERING_MODEL_ZHAO);
  EXPECT_ERROR(aerial_context_set_camera(ctx, "phone-x"), AERIAL_ERROR_NOT_FOUND, "phone-x");
  EXPECT_ERROR(aerial_context_set_camera(NULL, "srgb"), AERIAL_ERROR_INVALID_ARGUMENT, "context");
  CHECK(aerial_camera_count(&n) == AERIAL_OK && n >= 3);
  info.struct_size = 0;
  EXPECT_ERROR(aerial_camera_describe(0, &info), AERIAL_ERROR_INVALID_ARGUMENT, "struct_size");
  info.struct_size = (uint32_t)sizeof info;
  for (i = 0; i < n; ++i) {
    CHECK(aerial_camera_describe(i, &info) == AERIAL_OK);
    CHECK(aerial_context_set_camera(ctx, info.name) == AERIAL_OK);
  }
  EXPECT_ERROR(aerial_camera_describe(n, &info), AERIAL_ERROR_INVALID_ARGUMENT, "index");
  EXPECT_ERROR(aerial_context_camera_name(ctx, buf, (int32_t)sizeof buf),
               AERIAL_ERROR_BUFFER_TOO_SMALL, "capacity");
  CHECK(aerial_context_set_camera(ctx, "srgb") == AERIAL_OK);
  CHECK(aerial_context_camera_name(ctx, buf, (int32_t)sizeof buf) == AERIAL_OK &&
        strcmp(buf, "srgb") == 0);
}

static void write_file(const char* path, const char* text) {
  FILE* f = fopen(path, "w");
  if (!f) return;
  fputs(text, f);
  fclose(f);
}

static void test_camera_csv(aerial_context* ctx) {
  const char* good = "/tmp/aerial_abi_cam_good.csv";
  const char* bad = "/tmp/aerial_abi_cam_bad.csv";
  const char* trunc = "/tmp/aerial_abi_cam_trunc.csv";
  double wl[2] = {400.0, 700.0}, q[6] = {1, 1, 1, 1, 1, 1};
  write_file(
      good,
      "# test camera\nwavelength_nm,R,G,B\n400,0.2,0.5,1.0\n550,0.5,1.0,0.3\n700,1.0,0.2,0.0\n");
  write_file(bad, "wavelength_nm,r,g,b\n400,0.2,abc,1.0\n700,1,1,1\n");
  write_file(trunc, "wavelength_nm,r,g,b\n400,0.2,0.5\n");
  CHECK(aerial_context_load_camera_csv(ctx, good) == AERIAL_OK);
  EXPECT_ERROR(aerial_context_load_camera_csv(ctx, bad), AERIAL_ERROR_PARSE,
               "aerial_abi_cam_bad.csv:2");
  EXPECT_ERROR(aerial_context_load_camera_csv(ctx, trunc), AERIAL_ERROR_PARSE,
               "aerial_abi_cam_trunc.csv:2");
  EXPECT_ERROR(aerial_context_load_camera_csv(ctx, "/nonexistent/dir/cam.csv"), AERIAL_ERROR_IO,
               "/nonexistent/dir/cam.csv");
  EXPECT_ERROR(aerial_context_load_camera_csv(ctx, NULL), AERIAL_ERROR_INVALID_ARGUMENT, "path");
  CHECK(aerial_context_set_camera_sensitivity(ctx, wl, q, 2, "flat") == AERIAL_OK);
  q[3] = -1.0;
  EXPECT_ERROR(aerial_context_set_camera_sensitivity(ctx, wl, q, 2, "neg"),
               AERIAL_ERROR_INVALID_ARGUMENT, "rgb[1][0]");
  q[3] = 1.0;
  wl[1] = 300.0;
  EXPECT_ERROR(aerial_context_set_camera_sensitivity(ctx, wl, q, 2, "dec"),
               AERIAL_ERROR_INVALID_ARGUMENT, "wavelength_nm[1]");
  EXPECT_ERROR(aerial_context_set_camera_sensitivity(ctx, wl, q, 1, "one"),
               AERIAL_ERROR_INVALID_ARGUMENT, "count");
  remove(good);
  remove(bad);
  remove(trunc);
  CHECK(aerial_context_set_camera(ctx, "srgb") == AERIAL_OK);
}

static void test_lut(aerial_context* ctx) {
  aerial_lut_desc desc;
  aerial_atmosphere atm;
  uint64_t bytes = 0;
  float* tex;
  double s, p, u, v;
  aerial_lut_desc_defaults(&desc);
  aerial_atmosphere_defaults(&atm);
  CHECK(aerial_lut_size_bytes(&desc, &bytes) == AERIAL_OK && bytes == 256u * 16u);
  tex = (float*)malloc((size_t)bytes);
  EXPECT_ERROR(aerial_lut_fill(ctx, &atm, &desc, tex, bytes - 1), AERIAL_ERROR_BUFFER_TOO_SMALL,
               "capacity_bytes");
  EXPECT_ERROR(aerial_lut_fill(ctx, &atm, &desc, NULL, bytes), AERIAL_ERROR_INVALID_ARGUMENT,
               "texels");
  CHECK(aerial_lut_fill(ctx, &atm, &desc, tex, bytes) == AERIAL_OK);
  CHECK(tex[0] == 1.0f && tex[3] == 1.0f && tex[4 * 255 + 1] < tex[4 * 128 + 1]);
  EXPECT_ERROR(aerial_lut_write_exr(&desc, tex, "/nonexistent/dir/lut.exr"), AERIAL_ERROR_IO,
               "/nonexistent/dir/lut.exr");
  CHECK(aerial_lut_write_exr(&desc, tex, "/tmp/aerial_abi_lut.exr") == AERIAL_OK);
  remove("/tmp/aerial_abi_lut.exr");
  /* the documented mapping: column 128 of 256 holds s_max·(128/255)³ */
  CHECK(aerial_lut_texel_to_params(&desc, 128.0, 0.0, &s, &p) == AERIAL_OK);
  CHECK(fabs(s - desc.max_distance_m * pow(128.0 / 255.0, 3.0)) < 1e-6);
  CHECK(aerial_lut_params_to_uv(&desc, s, 0.0, &u, &v) == AERIAL_OK);
  CHECK(fabs(u - (128.0 + 0.5) / 256.0) < 1e-12 && fabs(v - 0.5) < 1e-12);
  desc.width = 1;
  EXPECT_ERROR(aerial_lut_size_bytes(&desc, &bytes), AERIAL_ERROR_INVALID_ARGUMENT, "width");
  desc.width = 256;
  desc.max_distance_m = -3.0;
  EXPECT_ERROR(aerial_lut_fill(ctx, &atm, &desc, tex, 4096), AERIAL_ERROR_INVALID_ARGUMENT,
               "max_distance_m");
  desc.max_distance_m = 1e5;
  desc.layout = 7;
  EXPECT_ERROR(aerial_lut_fill(ctx, &atm, &desc, tex, 4096), AERIAL_ERROR_INVALID_ARGUMENT,
               "layout");
  free(tex);
}

static void test_atmosphere(void) {
  aerial_atmosphere atm;
  double br = 0, bm = 0, vis = 0, t = 0;
  int32_t wc = -1;
  aerial_atmosphere_defaults(&atm);
  atm.turbidity = 1.6;
  CHECK(aerial_atmosphere_scattering_coefficients(&atm, 550.0, &br, &bm) == AERIAL_OK);
  CHECK(fabs(br * 1000.0 - 0.0141) < 1e-6 && fabs(bm * 1000.0 - 0.0639) < 0.0639 * 0.0055);
  EXPECT_ERROR(aerial_atmosphere_scattering_coefficients(&atm, 200.0, &br, &bm),
               AERIAL_ERROR_OUT_OF_DOMAIN, "wavelength_nm");
  CHECK(aerial_visibility_from_turbidity(&atm, &vis) == AERIAL_OK && vis > 40000.0);
  CHECK(aerial_turbidity_from_visibility(&atm, vis, &t) == AERIAL_OK && fabs(t - 1.6) < 1e-9);
  EXPECT_ERROR(aerial_turbidity_from_visibility(&atm, 0.0, &t), AERIAL_ERROR_INVALID_ARGUMENT,
               "visibility_m");
  EXPECT_ERROR(aerial_turbidity_from_visibility(&atm, 1e9, &t), AERIAL_ERROR_OUT_OF_DOMAIN,
               "visibility_m");
  CHECK(aerial_atmosphere_weather_class(&atm, &wc) == AERIAL_OK &&
        wc == AERIAL_WEATHER_CLASS_EXCEPTIONALLY_CLEAR);
  CHECK(strcmp(aerial_weather_class_name(AERIAL_WEATHER_CLASS_FOG), "fog") == 0);
}

static void test_context_options(void) {
  aerial_context_options o;
  aerial_context* c = NULL;
  aerial_context_options_defaults(&o);
  o.wavelength_step_nm = 3.0; /* does not divide 400 */
  EXPECT_ERROR(aerial_context_create(&o, &c), AERIAL_ERROR_INVALID_ARGUMENT, "wavelength_step_nm");
  CHECK(c == NULL);
  o.wavelength_step_nm = 1.0;
  o.thread_count = -2;
  EXPECT_ERROR(aerial_context_create(&o, &c), AERIAL_ERROR_INVALID_ARGUMENT, "thread_count");
  EXPECT_ERROR(aerial_context_create(NULL, NULL), AERIAL_ERROR_INVALID_ARGUMENT, "context");
  CHECK(aerial_context_destroy(NULL) == AERIAL_OK);
}

int main(void) {
  aerial_context* ctx = NULL;
  test_versions();
  if (aerial_context_create(NULL, &ctx) != AERIAL_OK) {
    fprintf(stderr, "context: %s\n", aerial_last_error());
    return 1;
  }
  test_attenuation_errors(ctx);
  test_names(ctx);
  test_camera_csv(ctx);
  test_lut(ctx);
  test_atmosphere();
  test_context_options();
  aerial_context_destroy(ctx);
  printf("%d checks, %d failed\n", g_checks, g_failures);
  return g_failures == 0 ? 0 : 1;
}
