/*
 * Render test of bindings/shaders/aerial.glsl on a real GL implementation (Mesa llvmpipe, headless
 * through EGL): LUTs filled by aerial_lut_fill() are uploaded as float textures, a full-screen
 * pass evaluates aerial_lut_uv() / aerial_lut_gamma() / aerial_apply_haze() for known distances
 * and row parameters, and the read-back values are compared with the C API:
 *   - the shader's texture coordinates against aerial_lut_params_to_uv()      (UV_TOLERANCE)
 *   - the sampled Γ and Eq. 16 against aerial_attenuation_compute() at the same (s, T | α)
 *     within 1/1024 (the LUT's bilinear accuracy) + float tolerance (GAMMA_TOLERANCE)
 *
 * Usage: lut_render_test PATH/TO/aerial.glsl
 * Exit status 0 when every case passes, 1 on a failed comparison, 2 when GL/EGL is unusable.
 */
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aerial/aerial.h"

#define GRID 64 /* GRID × GRID test points per case */

/* uv from float32 pow/log in the shader vs the double C mapping: GLSL ES 3.00 gives pow/log a few
 * ULP (≈ 1e-6 relative); 1e-5 is 1/400 of a texel of a 256-wide LUT. */
static const double UV_TOLERANCE = 1e-5;
/* The LUT's bilinear interpolation error bound (≤ 1/1024 at the default resolution),
 * plus float32 texel storage and shader arithmetic (a few 1e-7) with margin. */
static const double GAMMA_TOLERANCE = 1.0 / 1024.0 + 2e-5;
/* RGBA16F texels add half-float rounding: 2^-11 relative on Γ ≤ 1. */
static const double HALF_EXTRA_TOLERANCE = 1.0 / 2048.0;
/* Inverse Eq. 16 in float32: rounding of I (≈ 1e-7) amplified by 1/max(Γ, floor) ≤ 20. */
static const double REMOVE_TOLERANCE = 1e-5;
/* Depth reconstruction in float32: the window-space depth is given exactly (as a float) to both
 * sides; the shader's n·f/(f − d·(f − n)) loses ≈ 6e-8·(f − n)·z/(n·f) relative to rounding of
 * d·(f − n), i.e. 1.2e-4 at eye depth z = 1000 with n = 0.5, f = 5000 (the points go to 1000). */
static const double DEPTH_RELATIVE_TOLERANCE = 2e-4;

static int failures = 0;

#define AERIAL_CHECK(call)                                                                        \
  do {                                                                                            \
    aerial_status s_ = (call);                                                                    \
    if (s_ != AERIAL_OK) {                                                                        \
      fprintf(stderr, "%s:%d: %s -> %s: %s\n", __FILE__, __LINE__, #call, aerial_status_name(s_), \
              aerial_last_error());                                                               \
      exit(1);                                                                                    \
    }                                                                                             \
  } while (0)

static char* read_file(const char* path) {
  FILE* f = fopen(path, "rb");
  if (!f) {
    perror(path);
    exit(2);
  }
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char* s = malloc((size_t)n + 1);
  if (fread(s, 1, (size_t)n, f) != (size_t)n) {
    perror(path);
    exit(2);
  }
  s[n] = 0;
  fclose(f);
  return s;
}

static GLuint compile(GLenum type, const char* const* parts, int count) {
  GLuint sh = glCreateShader(type);
  glShaderSource(sh, count, parts, NULL);
  glCompileShader(sh);
  GLint ok = 0;
  glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(sh, sizeof log, NULL, log);
    fprintf(stderr, "shader compile failed:\n%s\n", log);
    exit(1);
  }
  return sh;
}

static const char* kVertex =
    "#version 300 es\n"
    "void main() {\n"
    "  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));\n"
    "  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);\n"
    "}\n";

static const char* kPrologue =
    "#version 300 es\nprecision highp float;\nprecision highp int;\n"
    "precision highp sampler2D;\n";

static const char* kFragmentMain =
    "uniform sampler2D u_lut;\n"
    "uniform sampler2D u_params;\n"
    "uniform int u_layout;\n"
    "uniform int u_mode;\n"
    "uniform float u_max_distance_m;\n"
    "uniform vec2 u_row_range;\n"
    "uniform vec3 u_color;\n"
    "uniform vec3 u_airlight;\n"
    "out vec4 frag;\n"
    "void main() {\n"
    "  vec4 p = texelFetch(u_params, ivec2(gl_FragCoord.xy), 0);\n"
    "  vec2 size = vec2(textureSize(u_lut, 0));\n"
    "  if (u_mode == 0) {\n"
    "    frag = vec4(aerial_lut_uv(p.x, p.y, u_layout, size, u_max_distance_m, u_row_range), 0.0,"
    " 1.0);\n"
    "  } else {\n"
    "    vec3 g = aerial_lut_gamma(u_lut, p.x, p.y, u_layout, u_max_distance_m, u_row_range);\n"
    "    vec3 hazy = aerial_apply_haze(u_color, g, u_airlight);\n"
    "    frag = u_mode == 1 ? vec4(g, 1.0) : u_mode == 2 ? vec4(hazy, 1.0)\n"
    "         : vec4(aerial_remove_haze(hazy, g, u_airlight, 0.05), 1.0);\n"
    "  }\n"
    "}\n";

static const char* kFragmentDepth =
    "uniform sampler2D u_params;\n"
    "uniform mat4 u_inverse_projection;\n"
    "uniform float u_near;\n"
    "uniform float u_far;\n"
    "out vec4 frag;\n"
    "void main() {\n"
    "  vec4 p = texelFetch(u_params, ivec2(gl_FragCoord.xy), 0);\n"
    "  float z = aerial_linear_depth(p.x, u_near, u_far);\n"
    "  float s = aerial_view_distance(p.x, p.yz, u_inverse_projection);\n"
    "  float s2 = aerial_view_distance_from_linear_depth(z, vec3(p.w, 0.0, -1.0));\n"
    "  frag = vec4(z, s, s2, 1.0);\n"
    "}\n";

typedef struct {
  const char* name;
  int32_t layout;
  int32_t texel_format;
  int32_t width, height;
  double max_distance_m;
  double row_min, row_max;
} lut_case;

static double frand(unsigned* state) {
  *state = *state * 1664525u + 1013904223u;
  return (double)(*state >> 8) / (double)(1u << 24);
}

/* Γ by the C API at (s, row parameter) for a case. */
static void reference_gamma(const aerial_context* ctx, const aerial_atmosphere* base,
                            const lut_case* c, double s, double row, double g[3]) {
  aerial_atmosphere atm = *base;
  double elevation = 0.0;
  if (c->layout == AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY) atm.turbidity = row;
  if (c->layout == AERIAL_LUT_LAYOUT_DISTANCE_ELEVATION) {
    /* float(π/2) is 4e-8 above π/2: keep the C call inside its documented domain */
    const double half_pi = 1.57079632679489661923;
    elevation = row > half_pi ? half_pi : (row < -half_pi ? -half_pi : row);
  }
  AERIAL_CHECK(aerial_attenuation_compute(ctx, &atm, elevation, &s, 1, g));
}

static void run_case(const aerial_context* ctx, GLuint program, const lut_case* c) {
  aerial_lut_desc desc;
  AERIAL_CHECK(aerial_lut_desc_defaults(&desc));
  desc.layout = c->layout;
  desc.texel_format = c->texel_format;
  desc.width = c->width;
  desc.height = c->height;
  desc.max_distance_m = c->max_distance_m;
  if (c->layout == AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY) {
    desc.turbidity_min = c->row_min;
    desc.turbidity_max = c->row_max;
  } else if (c->layout == AERIAL_LUT_LAYOUT_DISTANCE_ELEVATION) {
    desc.elevation_min_rad = c->row_min;
    desc.elevation_max_rad = c->row_max;
  }
  aerial_atmosphere atm;
  AERIAL_CHECK(aerial_atmosphere_defaults(&atm));
  atm.turbidity = 3.7;
  atm.observer_height_m = 300.0;

  uint64_t bytes = 0;
  AERIAL_CHECK(aerial_lut_size_bytes(&desc, &bytes));
  int32_t height = c->layout == AERIAL_LUT_LAYOUT_DISTANCE ? 1 : c->height;
  void* texels = malloc(bytes);
  AERIAL_CHECK(aerial_lut_fill(ctx, &atm, &desc, texels, bytes));

  GLuint lut_tex, param_tex, out_tex, fbo;
  glGenTextures(1, &lut_tex);
  glBindTexture(GL_TEXTURE_2D, lut_tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (c->texel_format == AERIAL_TEXEL_FORMAT_RGBA16F)
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA16F, c->width, height, 0, GL_RGBA, GL_HALF_FLOAT, texels);
  else
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, c->width, height, 0, GL_RGBA, GL_FLOAT, texels);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);

  /* Test points: (s, row parameter). Row 0 of the grid probes the exact ends and the texel
   * centres; the last row goes out of range (clamped: uv only); the rest are random. */
  static float params[GRID * GRID * 4];
  unsigned rng = 12345u + (unsigned)c->layout * 7u + (unsigned)c->texel_format;
  for (int k = 0; k < GRID * GRID; ++k) {
    double a = frand(&rng), b = frand(&rng);
    double s = (k & 1) ? c->max_distance_m * a * a * a : c->max_distance_m * a;
    double row = c->row_min + (c->row_max - c->row_min) * b;
    if (k < GRID) { /* ends and texel centres */
      double x = (double)(k % 8) / 7.0 * (c->width - 1);
      double y = (double)(k / 8) / 7.0 * (height - 1);
      AERIAL_CHECK(aerial_lut_texel_to_params(&desc, x, y, &s, &row));
      if (c->layout == AERIAL_LUT_LAYOUT_DISTANCE) row = 0.0;
    }
    if (k >= GRID * (GRID - 1)) { /* out of range: clamped by both sides */
      s = c->max_distance_m * (1.0 + 2.0 * a);
      row = (k & 2) ? c->row_max + 3.0 * b : c->row_min - 3.0 * b;
    }
    if (c->layout == AERIAL_LUT_LAYOUT_DISTANCE) row = 0.0;
    params[4 * k + 0] = (float)s;
    params[4 * k + 1] = (float)row;
    params[4 * k + 2] = 0.0f;
    params[4 * k + 3] = 0.0f;
  }
  glGenTextures(1, &param_tex);
  glBindTexture(GL_TEXTURE_2D, param_tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, GRID, GRID, 0, GL_RGBA, GL_FLOAT, params);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);

  glGenTextures(1, &out_tex);
  glBindTexture(GL_TEXTURE_2D, out_tex);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, GRID, GRID);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, out_tex, 0);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    fprintf(stderr, "RGBA32F framebuffer incomplete (EXT_color_buffer_float missing?)\n");
    exit(2);
  }
  glViewport(0, 0, GRID, GRID);
  glUseProgram(program);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, lut_tex);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, param_tex);
  glUniform1i(glGetUniformLocation(program, "u_lut"), 0);
  glUniform1i(glGetUniformLocation(program, "u_params"), 1);
  glUniform1i(glGetUniformLocation(program, "u_layout"), c->layout);
  glUniform1f(glGetUniformLocation(program, "u_max_distance_m"), (float)c->max_distance_m);
  glUniform2f(glGetUniformLocation(program, "u_row_range"), (float)c->row_min, (float)c->row_max);
  const float color[3] = {0.08f, 0.45f, 0.95f}, airlight[3] = {0.93f, 0.81f, 0.66f};
  glUniform3fv(glGetUniformLocation(program, "u_color"), 1, color);
  glUniform3fv(glGetUniformLocation(program, "u_airlight"), 1, airlight);

  static float out[4][GRID * GRID * 4];
  for (int mode = 0; mode < 4; ++mode) {
    glUniform1i(glGetUniformLocation(program, "u_mode"), mode);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glReadPixels(0, 0, GRID, GRID, GL_RGBA, GL_FLOAT, out[mode]);
  }
  GLenum err = glGetError();
  if (err != GL_NO_ERROR) {
    fprintf(stderr, "%s: GL error 0x%x\n", c->name, err);
    exit(1);
  }

  double tol_gamma =
      GAMMA_TOLERANCE + (c->texel_format == AERIAL_TEXEL_FORMAT_RGBA16F ? HALF_EXTRA_TOLERANCE : 0);
  double max_uv = 0, max_gamma = 0, max_haze = 0, max_remove = 0;
  int worst_k = -1, case_failures = 0;
  for (int k = 0; k < GRID * GRID; ++k) {
    /* the C side gets exactly the float the shader saw */
    double s = params[4 * k], row = params[4 * k + 1];
    double u, v;
    AERIAL_CHECK(aerial_lut_params_to_uv(&desc, s, row, &u, &v));
    double e_uv = fmax(fabs(out[0][4 * k] - u), fabs(out[0][4 * k + 1] - v));
    if (e_uv > max_uv) max_uv = e_uv;
    if (e_uv > UV_TOLERANCE) {
      if (case_failures++ < 5)
        fprintf(stderr, "%s: uv(s=%g, p=%g): shader (%.7f, %.7f) vs C (%.7f, %.7f)\n", c->name, s,
                row, out[0][4 * k], out[0][4 * k + 1], u, v);
    }
    if (k >= GRID * (GRID - 1)) continue; /* out of range: Γ is the clamped edge, not Γ(s) */
    double g[3];
    reference_gamma(ctx, &atm, c, s, row, g);
    for (int ch = 0; ch < 3; ++ch) {
      double eg = fabs(out[1][4 * k + ch] - g[ch]);
      double want = color[ch] * g[ch] + airlight[ch] * (1.0 - g[ch]);
      double eh = fabs(out[2][4 * k + ch] - want);
      if (eg > max_gamma) {
        max_gamma = eg;
        worst_k = k;
      }
      if (eh > max_haze) max_haze = eh;
      if (eg > tol_gamma || eh > tol_gamma) {
        if (case_failures++ < 5)
          fprintf(stderr, "%s: s=%g p=%g ch=%d: shader Γ %.6f vs C %.6f; Eq. 16 %.6f vs %.6f\n",
                  c->name, s, row, ch, out[1][4 * k + ch], g[ch], out[2][4 * k + ch], want);
      }
      /* inverse Eq. 16 on the shader's own hazy value and Γ, as aerial_render_remove() documents it:
       * I0 = I∞ + (I − I∞)/max(Γ, 0.05), ≥ 0. float32 rounding of I is amplified by ≤ 1/0.05. */
      double gs = out[1][4 * k + ch], hazy = out[2][4 * k + ch];
      double want_removed = fmax(airlight[ch] + (hazy - airlight[ch]) / fmax(gs, 0.05), 0.0);
      double er = fabs(out[3][4 * k + ch] - want_removed);
      if (er > max_remove) max_remove = er;
      if (er > REMOVE_TOLERANCE ||
          (gs >= 0.05 && fabs(out[3][4 * k + ch] - color[ch]) > REMOVE_TOLERANCE)) {
        if (case_failures++ < 5)
          fprintf(stderr, "%s: s=%g p=%g ch=%d: remove %.6f, want %.6f (object %.6f, Γ %.6f)\n",
                  c->name, s, row, ch, out[3][4 * k + ch], want_removed, color[ch], gs);
      }
    }
  }
  printf(
      "%-34s max |Δuv| %.2e (tol %.0e)  max |ΔΓ| %.2e  max |ΔEq.16| %.2e (tol %.2e)  "
      "max |Δremove| %.1e%s\n",
      c->name, max_uv, UV_TOLERANCE, max_gamma, max_haze, tol_gamma, max_remove,
      case_failures ? "  FAIL" : "  ok");
  if (worst_k >= 0 && case_failures)
    fprintf(stderr, "  worst Γ at s=%g p=%g\n", params[4 * worst_k], params[4 * worst_k + 1]);
  failures += case_failures;
  glDeleteFramebuffers(1, &fbo);
  GLuint texs[3] = {lut_tex, param_tex, out_tex};
  glDeleteTextures(3, texs);
  free(texels);
}

/* Depth buffer → view distance: points in a GL perspective frustum are projected in double, their
 * window-space depth and screen uv handed to the shader as floats, and the shader's eye depth and
 * view distance compared with the same reconstruction done in double from those floats. */
static void run_depth_case(GLuint program) {
  const double n = 0.5, f = 5000.0, fovy = 1.0471975511965976, aspect = 1.25;
  const double fy = 1.0 / tan(fovy / 2);
  /* GL perspective P and its inverse (row-major) */
  const double P[4][4] = {{fy / aspect, 0, 0, 0},
                          {0, fy, 0, 0},
                          {0, 0, (f + n) / (n - f), 2 * f * n / (n - f)},
                          {0, 0, -1, 0}};
  const double Pi[4][4] = {{aspect / fy, 0, 0, 0},
                           {0, 1 / fy, 0, 0},
                           {0, 0, 0, -1},
                           {0, 0, (n - f) / (2 * f * n), (f + n) / (2 * f * n)}};
  static float params[GRID * GRID * 4], out[GRID * GRID * 4];
  unsigned rng = 777u;
  /* AERIAL_TEST_REVERSED_DEPTH=1: the depth buffer is reversed (1 at the near plane), as the
   * include is told by AERIAL_DEPTH_REVERSED 1 (or UNITY_REVERSED_Z 1 in HLSL): the shader gets
   * 1 − depth and must give the same distances from the same conventional matrix. */
  const char* reversed_env = getenv("AERIAL_TEST_REVERSED_DEPTH");
  const int reversed = reversed_env && reversed_env[0] == '1';
  for (int k = 0; k < GRID * GRID; ++k) {
    double depth = exp(log(1.0) + (log(1000.0) - log(1.0)) * frand(&rng)); /* eye depth 1..1000 */
    double px = (2 * frand(&rng) - 1) * depth * aspect / fy,
           py = (2 * frand(&rng) - 1) * depth / fy;
    double v[4] = {px, py, -depth, 1}, clip[4] = {0, 0, 0, 0};
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) clip[r] += P[r][c] * v[c];
    params[4 * k + 0] = (float)(reversed ? 1 - (clip[2] / clip[3] + 1) / 2 : (clip[2] / clip[3] + 1) / 2);
    params[4 * k + 1] = (float)((clip[0] / clip[3] + 1) / 2);
    params[4 * k + 2] = (float)((clip[1] / clip[3] + 1) / 2);
    params[4 * k + 3] = (float)(px / depth); /* view ray (x/z, 0, -1) for the linear-depth form */
  }
  GLuint tex, out_tex, fbo;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, GRID, GRID, 0, GL_RGBA, GL_FLOAT, params);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glGenTextures(1, &out_tex);
  glBindTexture(GL_TEXTURE_2D, out_tex);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, GRID, GRID);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, out_tex, 0);
  glViewport(0, 0, GRID, GRID);
  glUseProgram(program);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, tex);
  glUniform1i(glGetUniformLocation(program, "u_params"), 1);
  float m[16];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[4 * c + r] = (float)Pi[r][c]; /* column-major */
  glUniformMatrix4fv(glGetUniformLocation(program, "u_inverse_projection"), 1, GL_FALSE, m);
  glUniform1f(glGetUniformLocation(program, "u_near"), (float)n);
  glUniform1f(glGetUniformLocation(program, "u_far"), (float)f);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glReadPixels(0, 0, GRID, GRID, GL_RGBA, GL_FLOAT, out);
  double worst = 0;
  int bad = 0;
  for (int k = 0; k < GRID * GRID; ++k) {
    double d = reversed ? 1 - (double)params[4 * k] : params[4 * k], u = params[4 * k + 1],
           w = params[4 * k + 2];
    double ndc[4] = {2 * u - 1, 2 * w - 1, 2 * d - 1, 1}, q[4] = {0, 0, 0, 0};
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) q[r] += Pi[r][c] * ndc[c];
    double z = -q[2] / q[3];
    double dist = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]) / fabs(q[3]);
    double ray = params[4 * k + 3];
    double dist2 = z * sqrt(ray * ray + 1.0);
    double e = fmax(fabs(out[4 * k] - z) / z,
                    fmax(fabs(out[4 * k + 1] - dist) / dist, fabs(out[4 * k + 2] - dist2) / dist2));
    if (e > worst) worst = e;
    if (e > DEPTH_RELATIVE_TOLERANCE && bad++ < 5)
      fprintf(stderr, "depth: d=%.9g uv=(%g,%g): shader z %.6g s %.6g s2 %.6g vs %.6g %.6g %.6g\n",
              d, u, w, out[4 * k], out[4 * k + 1], out[4 * k + 2], z, dist, dist2);
  }
  printf("%-34s max relative error %.2e (tol %.0e)%s\n",
         reversed ? "reversed depth → view distance" : "depth → view distance", worst,
         DEPTH_RELATIVE_TOLERANCE, bad ? "  FAIL" : "  ok");
  failures += bad;
  glDeleteFramebuffers(1, &fbo);
  GLuint texs[2] = {tex, out_tex};
  glDeleteTextures(2, texs);
}

static int has_extension(const char* name) {
  GLint n = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &n);
  for (GLint i = 0; i < n; ++i)
    if (strcmp((const char*)glGetStringi(GL_EXTENSIONS, (GLuint)i), name) == 0) return 1;
  return 0;
}

static int init_egl(void) {
  EGLDisplay dpy = EGL_NO_DISPLAY;
  PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display =
      (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
  if (get_platform_display)
    dpy = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
  EGLint major, minor;
  if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, &major, &minor)) {
    dpy = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, &major, &minor)) {
      fprintf(stderr, "no EGL display (surfaceless or default)\n");
      return 0;
    }
  }
  if (!eglBindAPI(EGL_OPENGL_ES_API)) return 0;
  EGLint attribs_pbuffer[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_SURFACE_TYPE,
                              EGL_PBUFFER_BIT, EGL_NONE};
  EGLint attribs_any[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_NONE};
  EGLConfig config;
  EGLint n = 0;
  EGLSurface surface = EGL_NO_SURFACE;
  if (eglChooseConfig(dpy, attribs_pbuffer, &config, 1, &n) && n == 1) {
    EGLint pb[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
    surface = eglCreatePbufferSurface(dpy, config, pb);
  } else if (!eglChooseConfig(dpy, attribs_any, &config, 1, &n) || n != 1) {
    fprintf(stderr, "no EGL config for OpenGL ES 3\n");
    return 0;
  }
  EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0, EGL_NONE};
  EGLContext context = eglCreateContext(dpy, config, EGL_NO_CONTEXT, ctx_attribs);
  if (context == EGL_NO_CONTEXT || !eglMakeCurrent(dpy, surface, surface, context)) {
    fprintf(stderr, "cannot create/make current an OpenGL ES 3 context (EGL error 0x%x)\n",
            eglGetError());
    return 0;
  }
  printf("GL: %s | %s | %s\n", glGetString(GL_VENDOR), glGetString(GL_RENDERER),
         glGetString(GL_VERSION));
  return 1;
}

int main(int argc, char** argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s PATH/TO/aerial.glsl\n", argv[0]);
    return 2;
  }
  printf("libaerial %s (ABI %u)\n", aerial_version_string(), aerial_abi_version());
  if (!init_egl()) return 2;
  if (!has_extension("GL_EXT_color_buffer_float") ||
      !has_extension("GL_OES_texture_float_linear")) {
    fprintf(stderr, "GL_EXT_color_buffer_float and GL_OES_texture_float_linear are required\n");
    return 2;
  }
  char* include = read_file(argv[1]);
  const char* fs_parts[3] = {kPrologue, include, kFragmentMain};
  GLuint vs = compile(GL_VERTEX_SHADER, &kVertex, 1);
  GLuint fs = compile(GL_FRAGMENT_SHADER, fs_parts, 3);
  GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  GLint linked = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &linked);
  if (!linked) {
    char log[4096];
    glGetProgramInfoLog(program, sizeof log, NULL, log);
    fprintf(stderr, "link failed:\n%s\n", log);
    return 1;
  }
  const char* depth_parts[3] = {kPrologue, include, kFragmentDepth};
  GLuint fs_depth = compile(GL_FRAGMENT_SHADER, depth_parts, 3);
  GLuint depth_program = glCreateProgram();
  glAttachShader(depth_program, vs);
  glAttachShader(depth_program, fs_depth);
  glLinkProgram(depth_program);
  glGetProgramiv(depth_program, GL_LINK_STATUS, &linked);
  if (!linked) {
    fprintf(stderr, "depth program link failed\n");
    return 1;
  }
  GLuint vao;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);

  aerial_context* ctx = NULL;
  AERIAL_CHECK(aerial_context_create(NULL, &ctx));
  AERIAL_CHECK(aerial_context_set_camera(ctx, "nikon-d5100"));

  const double pi = 3.14159265358979323846;
  const lut_case cases[] = {
      {"distance 256 rgba32f", AERIAL_LUT_LAYOUT_DISTANCE, AERIAL_TEXEL_FORMAT_RGBA32F, 256, 1, 100000.0, 0, 0},
      {"distance 1000 rgba32f (30 km)", AERIAL_LUT_LAYOUT_DISTANCE, AERIAL_TEXEL_FORMAT_RGBA32F, 1000, 1, 30000.0,
       0, 0},
      {"distance-turbidity 256x64 rgba32f", AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY, AERIAL_TEXEL_FORMAT_RGBA32F,
       256, 64, 100000.0, 1.0, 20.0},
      {"distance-turbidity 256x64 rgba16f", AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY, AERIAL_TEXEL_FORMAT_RGBA16F,
       256, 64, 100000.0, 1.0, 20.0},
      {"distance-turbidity 512x96 [1.5,9]", AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY, AERIAL_TEXEL_FORMAT_RGBA32F,
       512, 96, 60000.0, 1.5, 9.0},
      {"distance-elevation 256x64 rgba32f", AERIAL_LUT_LAYOUT_DISTANCE_ELEVATION, AERIAL_TEXEL_FORMAT_RGBA32F,
       256, 64, 100000.0, 0.0, pi / 2},
      {"distance-elevation 256x64 [-0.2,1]", AERIAL_LUT_LAYOUT_DISTANCE_ELEVATION, AERIAL_TEXEL_FORMAT_RGBA32F,
       256, 64, 100000.0, -0.2, 1.0},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) run_case(ctx, program, &cases[i]);
  run_depth_case(depth_program);
  aerial_context_destroy(ctx);
  free(include);
  if (failures) {
    fprintf(stderr, "%d comparison(s) failed\n", failures);
    return 1;
  }
  printf("all shader LUT cases passed\n");
  return 0;
}
