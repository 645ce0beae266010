/* Struct-size probe: every extensible struct (first field `uint32_t struct_size`) and
 * every entry point that takes one, for every struct_size from 0 to sizeof + 8.
 *
 * The structs, their fields (offsetof/sizeof) and the list of entry points come from the header's
 * AST (tests/abi/header_model.py --fields-header, run by CMake into probe_fields.h): nothing is
 * listed by hand except how to call each entry point, and an entry point the header gains without
 * a call here fails the test.
 *
 * Per call, the struct under test is a buffer of sizeof + 16 bytes: the whole fields inside
 * struct_size hold valid values (the defaults), every other byte (a field cut by struct_size, the
 * bytes past it) a canary pattern. Then:
 *  - struct_size below the end of the struct's first ABI version (the fields before the header's
 *    "--- appended ... ---" comment) must give a status, not AERIAL_OK (see kMinAccepted);
 *  - struct_size above sizeof (a newer header's struct) is refused with
 *    AERIAL_ERROR_INVALID_ARGUMENT and a message saying so, and the struct is not written;
 *  - an input (pointer to const) is never written, not one byte;
 *  - an output is written only in whole fields inside struct_size: every byte of a cut field and
 *    every byte past struct_size still holds the canary (before the fix struct_size 12 of the
 *    estimate result received bytes 8–11 of the turbidity double);
 *  - an input is read only in whole fields inside struct_size: the call gives the same status and
 *    the same outputs as with struct_size rounded down to whole fields and the defaults (not the
 *    canary) in every byte past it.
 * The initialisers (*_defaults) set struct_size themselves: they must write sizeof bytes exactly.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aerial/aerial.h"
#ifndef AERIAL_PROBE_NO_MODEL
#include "probe_fields.h"
#endif

#define PATTERN 0xA5
#define OUT_CAP 8192
#define SLACK 16

#ifdef AERIAL_PROBE_NO_MODEL
int main(void) {
  fprintf(stderr,
          "struct_size probe: no header model (clang-14 was not found when the build was "
          "configured; apt-get install clang-14 and reconfigure)\n");
  return 1;
}
#else

/* ---------------------------------------------------------------------------------------------- */
/* Fixtures                                                                                       */
/* ---------------------------------------------------------------------------------------------- */
enum { SKY = 48, IMG_W = 8, IMG_H = 4, RENDER = 16, NSAMPLES = 40 };
static aerial_context* g_ctx;
static aerial_camera_profile* g_profile; /* with every section, for its describe and projection */
static float g_sky[SKY * SKY * 3];
static aerial_image_view g_sky_view;
static float g_src[IMG_W * IMG_H * 3], g_dst[IMG_W * IMG_H * 3], g_depth[IMG_W * IMG_H];
static aerial_image_view g_src_view, g_dst_view, g_depth_view;
static aerial_direction g_sun, g_dirs[NSAMPLES];
static double g_lum[NSAMPLES];
static const char* g_calib = "struct_size_probe_calib.yaml";
static const char* g_exr = "struct_size_probe_lut.exr";

static void view(aerial_image_view* v, void* data, int w, int h, int channels, int32_t format) {
  v->data = data;
  v->width = w;
  v->height = h;
  v->stride_bytes = (int64_t)w * channels * (int64_t)sizeof(float);
  v->format = format;
  v->transfer = AERIAL_TRANSFER_FUNCTION_LINEAR;
}

/* The valid content of a struct (its defaults, with the fixtures' sizes) into buf. */
static int base_content(const char* name, void* buf) {
  if (!strcmp(name, "aerial_atmosphere")) {
    aerial_atmosphere* a = (aerial_atmosphere*)buf;
    if (aerial_atmosphere_defaults(a) != AERIAL_OK) return 0;
    a->turbidity = 3.0;
    return 1;
  }
  if (!strcmp(name, "aerial_context_options"))
    return aerial_context_options_defaults((aerial_context_options*)buf) == AERIAL_OK;
  if (!strcmp(name, "aerial_camera_info")) { /* no initialiser: zeros and the size */
    aerial_camera_info* c = (aerial_camera_info*)buf;
    memset(c, 0, sizeof *c);
    c->struct_size = sizeof *c;
    return 1;
  }
  if (!strcmp(name, "aerial_lut_desc")) {
    aerial_lut_desc* d = (aerial_lut_desc*)buf;
    if (aerial_lut_desc_defaults(d) != AERIAL_OK) return 0;
    d->layout = AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY;
    d->width = 8;
    d->height = 4;
    return 1;
  }
  if (!strcmp(name, "aerial_projection")) {
    aerial_projection* p = (aerial_projection*)buf;
    if (aerial_projection_defaults(p) != AERIAL_OK) return 0;
    p->width = SKY;
    p->height = SKY;
    return 1;
  }
  if (!strcmp(name, "aerial_sun_query")) {
    aerial_sun_query* q = (aerial_sun_query*)buf;
    if (aerial_sun_query_defaults(q) != AERIAL_OK) return 0;
    q->unix_time_s = 1369669500.0;
    q->latitude_deg = 35.7;
    q->longitude_deg = 139.7;
    return 1;
  }
  if (!strcmp(name, "aerial_sun_position"))
    return aerial_sun_position_defaults((aerial_sun_position*)buf) == AERIAL_OK;
  if (!strcmp(name, "aerial_estimate_options")) {
    aerial_estimate_options* o = (aerial_estimate_options*)buf;
    if (aerial_estimate_options_defaults(o) != AERIAL_OK) return 0;
    o->sample_count = 60;
    return 1;
  }
  if (!strcmp(name, "aerial_estimate_result"))
    return aerial_estimate_result_defaults((aerial_estimate_result*)buf) == AERIAL_OK;
  if (!strcmp(name, "aerial_tracker_options"))
    return aerial_tracker_options_defaults((aerial_tracker_options*)buf) == AERIAL_OK;
  if (!strcmp(name, "aerial_tracker_result"))
    return aerial_tracker_result_defaults((aerial_tracker_result*)buf) == AERIAL_OK;
  if (!strcmp(name, "aerial_sky_render_desc"))
    return aerial_sky_render_desc_defaults((aerial_sky_render_desc*)buf) == AERIAL_OK;
  if (!strcmp(name, "aerial_render_options"))
    return aerial_render_options_defaults((aerial_render_options*)buf) == AERIAL_OK;
  if (!strcmp(name, "aerial_render_report"))
    return aerial_render_report_defaults((aerial_render_report*)buf) == AERIAL_OK;
  if (!strcmp(name, "aerial_image_save_options"))
    return aerial_image_save_options_defaults((aerial_image_save_options*)buf) == AERIAL_OK;
  if (!strcmp(name, "aerial_sun_fit_options")) {
    aerial_sun_fit_options* f = (aerial_sun_fit_options*)buf;
    if (aerial_sun_fit_options_defaults(f) != AERIAL_OK) return 0;
    f->latitude_deg = 35.7;
    f->longitude_deg = 139.7;
    f->width = f->height = SKY;
    return 1;
  }
  if (!strcmp(name, "aerial_sun_fit_result"))
    return aerial_sun_fit_result_defaults((aerial_sun_fit_result*)buf) == AERIAL_OK;
  if (!strcmp(name, "aerial_camera_profile_info")) { /* no initialiser: zeros and the size */
    aerial_camera_profile_info* c = (aerial_camera_profile_info*)buf;
    memset(c, 0, sizeof *c);
    c->struct_size = sizeof *c;
    return 1;
  }
  if (!strcmp(name, "aerial_sky_mask_options"))
    return aerial_sky_mask_options_defaults((aerial_sky_mask_options*)buf) == AERIAL_OK;
  return 0; /* a struct new to the header: no content known here */
}

/* Full, valid instances of the other arguments. */
static aerial_atmosphere atm(void) {
  aerial_atmosphere a;
  base_content("aerial_atmosphere", &a);
  return a;
}
static aerial_projection proj(void) {
  aerial_projection p;
  base_content("aerial_projection", &p);
  return p;
}
static aerial_lut_desc lut(void) {
  aerial_lut_desc d;
  base_content("aerial_lut_desc", &d);
  return d;
}
static aerial_estimate_options eopts(void) {
  aerial_estimate_options o;
  base_content("aerial_estimate_options", &o);
  return o;
}
static aerial_render_options ropts(void) {
  aerial_render_options o;
  aerial_render_options_defaults(&o);
  return o;
}

/* ---------------------------------------------------------------------------------------------- */
/* One call per entry point: S is the struct under test (parameter `param`), every other argument */
/* a valid fixture; outputs are copied into out (compared between calls).                         */
/* ---------------------------------------------------------------------------------------------- */
#define IS(f, p) (!strcmp(fn, f) && param == (p))
#define ARG(p, T, fixture) (param == (p) ? (T*)s : &(fixture))

static aerial_status call(const char* fn, int param, void* s, unsigned char* out) {
  double* o = (double*)out;
  aerial_atmosphere a1 = atm(), a2 = atm();
  aerial_projection p = proj();
  aerial_lut_desc d = lut();
  aerial_estimate_options eo = eopts();
  aerial_estimate_result er;
  aerial_render_options ro = ropts();
  aerial_render_report rr;
  aerial_tracker_options to;
  aerial_tracker_result tr;
  aerial_status st;
  a2.turbidity = 6.0;
  aerial_estimate_result_defaults(&er);
  aerial_render_report_defaults(&rr);
  aerial_tracker_options_defaults(&to);
  aerial_tracker_result_defaults(&tr);
  if (IS("aerial_atmosphere_scattering_coefficients", 0))
    return aerial_atmosphere_scattering_coefficients((aerial_atmosphere*)s, 550.0, &o[0], &o[1]);
  if (IS("aerial_visibility_from_turbidity", 0))
    return aerial_visibility_from_turbidity((aerial_atmosphere*)s, &o[0]);
  if (IS("aerial_turbidity_from_visibility", 0))
    return aerial_turbidity_from_visibility((aerial_atmosphere*)s, 20000.0, &o[0]);
  if (IS("aerial_atmosphere_weather_class", 0))
    return aerial_atmosphere_weather_class((aerial_atmosphere*)s, (int32_t*)out);
  if (IS("aerial_context_create", 0)) {
    aerial_context* c = NULL;
    st = aerial_context_create((aerial_context_options*)s, &c);
    if (st == AERIAL_OK) {
      st = aerial_context_max_image_pixels(c, (int64_t*)out);
      if (st == AERIAL_OK) st = aerial_attenuation_compute(c, &a1, 0.1, g_lum, 4, &o[1]);
    }
    aerial_context_destroy(c);
    return st;
  }
  if (IS("aerial_camera_describe", 1)) return aerial_camera_describe(1, (aerial_camera_info*)s);
  if (IS("aerial_camera_profile_describe", 1))
    return aerial_camera_profile_describe(g_profile, (aerial_camera_profile_info*)s);
  if (IS("aerial_camera_profile_projection", 1))
    return aerial_camera_profile_projection(g_profile, (aerial_projection*)s);
  if (IS("aerial_attenuation_compute", 1) || IS("aerial_attenuation_compute_reference", 1)) {
    static const double dist[4] = {0.0, 100.0, 5000.0, 40000.0};
    return (!strcmp(fn, "aerial_attenuation_compute") ? aerial_attenuation_compute
                                                      : aerial_attenuation_compute_reference)(
        g_ctx, (aerial_atmosphere*)s, 0.1, dist, 4, o);
  }
  if (IS("aerial_lut_size_bytes", 0))
    return aerial_lut_size_bytes((aerial_lut_desc*)s, (uint64_t*)out);
  if (IS("aerial_lut_fill", 1) || IS("aerial_lut_fill", 2))
    return aerial_lut_fill(g_ctx, ARG(1, aerial_atmosphere, a1), ARG(2, aerial_lut_desc, d), out,
                           OUT_CAP);
  if (IS("aerial_lut_texel_to_params", 0))
    return aerial_lut_texel_to_params((aerial_lut_desc*)s, 3.5, 2.0, &o[0], &o[1]);
  if (IS("aerial_lut_params_to_uv", 0))
    return aerial_lut_params_to_uv((aerial_lut_desc*)s, 1234.0, 4.0, &o[0], &o[1]);
  if (IS("aerial_lut_write_exr", 0)) {
    float texels[8 * 4 * 4];
    aerial_lut_desc full = lut();
    if (aerial_lut_fill(g_ctx, &a1, &full, texels, sizeof texels) != AERIAL_OK)
      return AERIAL_ERROR_INTERNAL;
    st = aerial_lut_write_exr((aerial_lut_desc*)s, texels, g_exr);
    if (st == AERIAL_OK) { /* the file's pixels: what the descriptor made of them */
      aerial_image* owner = NULL;
      aerial_image_view img;
      memset(&img, 0, sizeof img);
      if (aerial_image_load(NULL, g_exr, &owner) == AERIAL_OK &&
          aerial_image_borrow(owner, &img) == AERIAL_OK) {
        o[0] = img.width;
        o[1] = img.height;
        o[2] = img.format;
      }
      aerial_image_destroy(owner);
    }
    remove(g_exr);
    return st;
  }
  if (IS("aerial_projection_load_calibration", 0))
    return aerial_projection_load_calibration((aerial_projection*)s, g_calib);
  if (IS("aerial_projection_pixel_to_direction", 0))
    return aerial_projection_pixel_to_direction((aerial_projection*)s, 30.5, 20.5,
                                                (aerial_direction*)out, (int32_t*)&o[2]);
  if (IS("aerial_projection_direction_to_pixel", 0))
    return aerial_projection_direction_to_pixel((aerial_projection*)s, g_sun, &o[0], &o[1],
                                                (int32_t*)&o[2]);
  if (IS("aerial_sun_position_compute", 0) || IS("aerial_sun_position_compute", 1)) {
    aerial_sun_query q;
    aerial_sun_position pos;
    base_content("aerial_sun_query", &q);
    aerial_sun_position_defaults(&pos);
    st = aerial_sun_position_compute(ARG(0, aerial_sun_query, q), ARG(1, aerial_sun_position, pos));
    if (param == 0) memcpy(out, &pos, sizeof pos);
    return st;
  }
  if (IS("aerial_projection_fit_to_sun", 2) || IS("aerial_projection_fit_to_sun", 3) ||
      IS("aerial_projection_fit_to_sun", 4)) {
    /* suns of a Tokyo morning every 30 min through the fixture's projection */
    aerial_sun_fix fix[6];
    aerial_sun_fit_options fo;
    aerial_projection fp;
    aerial_sun_fit_result fr;
    int k;
    base_content("aerial_sun_fit_options", &fo);
    base_content("aerial_projection", &fp);
    aerial_sun_fit_result_defaults(&fr);
    for (k = 0; k < 6; ++k) {
      aerial_sun_query q;
      aerial_sun_position sp;
      aerial_direction d;
      int32_t valid = 0;
      base_content("aerial_sun_query", &q);
      q.unix_time_s += 1800.0 * k;
      aerial_sun_position_defaults(&sp);
      aerial_sun_position_compute(&q, &sp);
      d.zenith_rad = sp.apparent_zenith_rad;
      d.azimuth_rad = sp.azimuth_rad;
      fix[k].unix_time_s = q.unix_time_s;
      aerial_projection_direction_to_pixel(&fp, d, &fix[k].x, &fix[k].y, &valid);
    }
    st = aerial_projection_fit_to_sun(fix, 6, ARG(2, aerial_sun_fit_options, fo),
                                      ARG(3, aerial_projection, fp),
                                      ARG(4, aerial_sun_fit_result, fr));
    if (param == 2) memcpy(out, &fr, sizeof fr);
    return st;
  }
  if (IS("aerial_sun_detect", 1))
    return aerial_sun_detect(&g_sky_view, (aerial_projection*)s, (aerial_direction*)out, &o[2]);
  if (IS("aerial_turbidity_estimate", 1) || IS("aerial_turbidity_estimate", 3) ||
      IS("aerial_turbidity_estimate", 4)) {
    st = aerial_turbidity_estimate(&g_sky_view, ARG(1, aerial_projection, p), g_sun,
                                   ARG(3, aerial_estimate_options, eo),
                                   ARG(4, aerial_estimate_result, er));
    if (param != 4) memcpy(out, &er, sizeof er);
    return st;
  }
  if (IS("aerial_turbidity_estimate_samples", 4) || IS("aerial_turbidity_estimate_samples", 5)) {
    st = aerial_turbidity_estimate_samples(g_dirs, g_lum, NSAMPLES, g_sun,
                                           ARG(4, aerial_estimate_options, eo),
                                           ARG(5, aerial_estimate_result, er));
    if (param != 5) memcpy(out, &er, sizeof er);
    return st;
  }
  if (IS("aerial_sky_mask_compute", 2) || IS("aerial_sky_mask_compute", 3)) {
    aerial_sky_mask_options mo;
    aerial_image_view m;
    aerial_sky_mask_options_defaults(&mo);
    memset(&m, 0, sizeof m);
    m.data = out; /* SKY × SKY bytes, within OUT_CAP */
    m.width = m.height = SKY;
    m.stride_bytes = SKY;
    m.format = AERIAL_PIXEL_FORMAT_R8;
    m.transfer = AERIAL_TRANSFER_FUNCTION_LINEAR;
    return aerial_sky_mask_compute(&g_sky_view, 1, ARG(2, aerial_projection, p),
                                   ARG(3, aerial_sky_mask_options, mo), &m);
  }
  if (IS("aerial_airlight_estimate", 1))
    return aerial_airlight_estimate(&g_sky_view, (aerial_projection*)s, 0.2, 95.0, o);
  if (IS("aerial_airlight_ring_estimate", 1))
    return aerial_airlight_ring_estimate(&g_sky_view, (aerial_projection*)s, 0.2, 95.0, 4,
                                         (float*)out);
  if (IS("aerial_tracker_create", 1) || IS("aerial_tracker_update", 2) ||
      IS("aerial_tracker_update", 5) || IS("aerial_tracker_update", 6) ||
      IS("aerial_tracker_update", 7)) {
    aerial_tracker* t = NULL;
    st = aerial_tracker_create(g_ctx, ARG(1, aerial_tracker_options, to), &t);
    if (st == AERIAL_OK) {
      st = aerial_tracker_update(t, &g_sky_view, ARG(2, aerial_projection, p), g_sun, 0.0,
                                 ARG(5, aerial_estimate_options, eo),
                                 ARG(6, aerial_tracker_result, tr),
                                 ARG(7, aerial_estimate_result, er));
      if (param != 6) memcpy(out, &tr, sizeof tr);
      if (param != 7) memcpy(out + sizeof tr, &er, sizeof er);
    }
    aerial_tracker_destroy(t);
    return st;
  }
  if (IS("aerial_tracker_atmosphere", 1)) {
    aerial_tracker* t = NULL;
    st = aerial_tracker_create(g_ctx, NULL, &t);
    if (st == AERIAL_OK)
      st = aerial_tracker_update(t, &g_sky_view, &p, g_sun, 0.0, NULL, &tr, NULL);
    if (st == AERIAL_OK) st = aerial_tracker_atmosphere(t, (aerial_atmosphere*)s);
    aerial_tracker_destroy(t);
    return st;
  }
  if (IS("aerial_image_save", 2)) {
    static const char* path = "struct_size_probe_image.exr";
    aerial_image* owner = NULL;
    aerial_image_view back;
    st = aerial_image_save(path, &g_src_view, (aerial_image_save_options*)s);
    if (st == AERIAL_OK && aerial_image_load(NULL, path, &owner) == AERIAL_OK &&
        aerial_image_borrow(owner, &back) == AERIAL_OK)
      memcpy(out, back.data, sizeof g_src); /* the pixels written */
    aerial_image_destroy(owner);
    remove(path);
    return st;
  }
  if (IS("aerial_sky_render", 0)) {
    aerial_image_view v;
    view(&v, out, RENDER, RENDER, 3, AERIAL_PIXEL_FORMAT_RGB32F);
    return aerial_sky_render((aerial_sky_render_desc*)s, &v, (double*)(out + RENDER * RENDER * 12));
  }
  if (!strcmp(fn, "aerial_render_apply") || !strcmp(fn, "aerial_render_remove") ||
      !strcmp(fn, "aerial_render_transfer")) {
    const int transfer = !strcmp(fn, "aerial_render_transfer");
    const int p_opts = transfer ? 6 : 5, p_report = transfer ? 7 : 6;
    aerial_render_options* opt = param == p_opts ? (aerial_render_options*)s : &ro;
    aerial_render_report* rep = param == p_report ? (aerial_render_report*)s : &rr;
    memset(g_dst, 0, sizeof g_dst);
    if (transfer)
      st = aerial_render_transfer(g_ctx, ARG(1, aerial_atmosphere, a1),
                                  ARG(2, aerial_atmosphere, a2), &g_src_view, &g_depth_view,
                                  &g_dst_view, opt, rep);
    else
      st = (!strcmp(fn, "aerial_render_apply") ? aerial_render_apply : aerial_render_remove)(
          g_ctx, ARG(1, aerial_atmosphere, a1), &g_src_view, &g_depth_view, &g_dst_view, opt, rep);
    memcpy(out, g_dst, sizeof g_dst);
    if (param != p_report) memcpy(out + sizeof g_dst, &rr, sizeof rr);
    return st;
  }
  return (aerial_status)-1; /* no call known for this entry point */
}

/* ---------------------------------------------------------------------------------------------- */
/* The probe                                                                                      */
/* ---------------------------------------------------------------------------------------------- */
/* Structs whose documented minimum struct_size is below their first version's end. */
static size_t min_accepted(const aerial_probe_struct* S) {
  /* aerial_estimate_result: written in whole fields down to the end of `turbidity` (capi/src/
   * estimate.cpp kResultMinSize), so a caller that reads only T may pass a short struct */
  if (!strcmp(S->name, "aerial_estimate_result")) return S->fields[1].offset + S->fields[1].size;
  return S->v1_end;
}

/* 1 if fields were appended after the first version (the header's "--- appended ... ---"). */
static int has_appended(const aerial_probe_struct* S) {
  const aerial_probe_field* last = &S->fields[S->field_count - 1];
  return S->v1_end < last->offset + last->size;
}

/* size rounded down to whole fields: the largest field boundary (a field's end, the next field's
 * offset after padding, or sizeof) not above it. */
static size_t whole_end(const aerial_probe_struct* S, size_t size) {
  size_t end = 0;
  int i;
  if (size >= S->size) return S->size;
  for (i = 0; i < S->field_count; ++i) {
    const size_t e = S->fields[i].offset + S->fields[i].size;
    const size_t next = i + 1 < S->field_count ? S->fields[i + 1].offset : S->size;
    if (e <= size && e > end) end = e;
    if (next <= size && next > end) end = next;
  }
  return end;
}

/* 1 if byte b belongs to a field that does not lie wholly inside size. */
static int cut_field(const aerial_probe_struct* S, size_t b, size_t size) {
  int i;
  for (i = 0; i < S->field_count; ++i)
    if (b >= S->fields[i].offset && b < S->fields[i].offset + S->fields[i].size)
      return S->fields[i].offset + S->fields[i].size > size;
  return 0; /* padding inside the size */
}

static const char* field_at(const aerial_probe_struct* S, size_t byte) {
  int i;
  for (i = 0; i < S->field_count; ++i)
    if (byte >= S->fields[i].offset && byte < S->fields[i].offset + S->fields[i].size)
      return S->fields[i].name;
  return byte >= S->size ? "(past sizeof)" : "(padding)";
}

/* buf: valid content up to `valid` bytes, then `tail` (the canary, or the rest of the defaults). */
static void prepare(const aerial_probe_struct* S, unsigned char* buf, size_t valid, size_t size,
                    int canary_tail) {
  unsigned char base[4096];
  uint32_t size32 = (uint32_t)size;
  memset(buf, PATTERN, S->size + SLACK);
  memset(base, PATTERN, sizeof base);
  base_content(S->name, base);
  memcpy(buf, base, canary_tail ? valid : S->size);
  memcpy(buf, &size32, sizeof size32);
}

static int failures;
#define FAIL(...)                  \
  do {                             \
    fprintf(stderr, "FAIL ");      \
    fprintf(stderr, __VA_ARGS__);  \
    fprintf(stderr, "\n");         \
    if (++failures > 400) exit(1); \
  } while (0)

static void probe_use(const aerial_probe_struct* S, const char* fn, int param, int input) {
  unsigned char buf[4096 + SLACK], before[4096 + SLACK], ref[4096 + SLACK];
  static unsigned char out[OUT_CAP], out_ref[OUT_CAP];
  size_t size, b, accepted = 0, first_ok = 0;
  for (size = 0; size <= S->size + 8; ++size) {
    const size_t whole = whole_end(S, size);
    aerial_status st, st_ref;
    prepare(S, buf, whole, size, 1);
    memcpy(before, buf, S->size + SLACK);
    memset(out, 0, sizeof out);
    st = call(fn, param, buf, out);
    if ((int)st == -1) {
      FAIL("%s (parameter %d, %s): the probe has no call for it", fn, param, S->name);
      return;
    }
    if (size > S->size) { /* a newer header's struct: refused, not one byte written */
      if (st != AERIAL_ERROR_INVALID_ARGUMENT ||
          !strstr(aerial_last_error(), "is larger than this library's"))
        FAIL("%s: %s.struct_size %zu > sizeof %zu: status %d '%s', expected a refusal", fn, S->name,
             size, S->size, (int)st, aerial_last_error());
      if (memcmp(buf, before, S->size + SLACK) != 0)
        FAIL("%s: %s.struct_size %zu > sizeof: the struct was written", fn, S->name, size);
      continue;
    }
    if (st == AERIAL_OK && accepted++ == 0) first_ok = size;
    /* every documented older size (from the first version's end up, for a struct with appended
     * fields) is accepted */
    if (size >= min_accepted(S) && (size == S->size || has_appended(S)) &&
        st == AERIAL_ERROR_INVALID_ARGUMENT && strstr(aerial_last_error(), "struct_size"))
      FAIL("%s: %s.struct_size %zu refused, at or above the first version's %zu: '%s'", fn, S->name,
           size, min_accepted(S), aerial_last_error());
    if (st == AERIAL_OK && size < min_accepted(S))
      FAIL("%s: %s.struct_size %zu accepted, below the first version's %zu", fn, S->name, size,
           min_accepted(S));
    for (b = 0; b < S->size + SLACK; ++b)
      if (buf[b] != before[b] && (input || b >= size || cut_field(S, b, size))) {
        FAIL("%s: %s.struct_size %zu (status %d): byte %zu (%s) written%s", fn, S->name, size,
             (int)st, b, field_at(S, b),
             input ? " in an input" : ", not a whole field inside the size");
        break;
      }
    if (!input) continue;
    /* the same call with the size rounded down to whole fields and defaults past it */
    prepare(S, ref, whole, whole, 0);
    memset(out_ref, 0, sizeof out_ref);
    st_ref = call(fn, param, ref, out_ref);
    if (st != st_ref || memcmp(out, out_ref, sizeof out) != 0)
      FAIL(
          "%s: %s.struct_size %zu read bytes at or past %zu (%s): status %d / outputs differ from "
          "struct_size %zu with defaults past it (status %d)",
          fn, S->name, size, whole, field_at(S, whole), (int)st, whole, (int)st_ref);
  }
  if (accepted == 0) FAIL("%s: no struct_size of %s accepted (not even sizeof)", fn, S->name);
  printf("  %-40s %-24s %-3s struct_size 0..%zu: %zu accepted (from %zu), above %zu refused\n", fn,
         S->name, input ? "in" : "out", S->size + 8, accepted, first_ok, S->size);
}

static void probe_initialiser(const aerial_probe_struct* S, const char* fn) {
  /* struct_size is the initialiser's output (callers need not set it): it writes the whole
   * struct, every byte of sizeof and none past it, and sets struct_size = sizeof. A caller built
   * against an older, smaller struct is therefore overrun. */
  unsigned char buf[4096 + SLACK];
  size_t b;
  uint32_t got;
  memset(buf, PATTERN, sizeof buf);
  if (!base_content(S->name, buf)) {
    FAIL("%s: failed (%s)", fn, aerial_last_error());
    return;
  }
  memcpy(&got, buf, sizeof got);
  if (got != S->size) FAIL("%s: struct_size %u, sizeof %zu", fn, got, S->size);
  for (b = S->size; b < S->size + SLACK; ++b)
    if (buf[b] != PATTERN) {
      FAIL("%s: wrote byte %zu, past sizeof %zu", fn, b, S->size);
      break;
    }
}

static const aerial_probe_struct* find_struct(const char* name) {
  int i;
  for (i = 0; i < AERIAL_PROBE_STRUCT_COUNT; ++i)
    if (!strcmp(aerial_probe_structs[i].name, name)) return &aerial_probe_structs[i];
  return NULL;
}

static int setup(void) {
  const double deg = 3.14159265358979323846 / 180.0;
  aerial_sky_render_desc desc;
  aerial_direction ref = {0, 0};
  FILE* f;
  int i;
  if (aerial_context_create(NULL, &g_ctx) != AERIAL_OK) return 0;
  {
    static const char profile[] =
        "{\"aerial_camera_profile\": 1, \"response\": {\"kind\": \"gamma\", \"exponent\": 2},"
        " \"vignetting\": {\"center_px\": [8, 8], \"radius_px\": 8, \"coefficients\": [-0.1]},"
        " \"geometry\": {\"kind\": \"fisheye-equisolid\", \"width\": 16, \"height\": 16},"
        " \"exposure\": {\"iso\": 200}}";
    if (aerial_camera_profile_from_json(profile, (int64_t)strlen(profile), &g_profile) != AERIAL_OK)
      return 0;
  }
  g_sun.zenith_rad = 40 * deg;
  g_sun.azimuth_rad = 135 * deg;
  for (i = 0; i < NSAMPLES; ++i) {
    g_dirs[i].zenith_rad = (10 + 2 * i) * deg;
    g_dirs[i].azimuth_rad = (37 * i % 360) * deg;
    if (aerial_sky_luminance_ratio(3.0, g_sun, g_dirs[i], ref, &g_lum[i]) != AERIAL_OK) return 0;
  }
  view(&g_sky_view, g_sky, SKY, SKY, 3, AERIAL_PIXEL_FORMAT_RGB32F);
  aerial_sky_render_desc_defaults(&desc);
  desc.turbidity = 3.0;
  desc.sun = g_sun;
  if (aerial_sky_render(&desc, &g_sky_view, NULL) != AERIAL_OK) return 0;
  for (i = 0; i < IMG_W * IMG_H; ++i) {
    g_src[3 * i] = 0.1f * (float)(i % 7);
    g_src[3 * i + 1] = 0.5f;
    g_src[3 * i + 2] = 0.9f;
    g_depth[i] = (float)(100 * i * i);
  }
  view(&g_src_view, g_src, IMG_W, IMG_H, 3, AERIAL_PIXEL_FORMAT_RGB32F);
  view(&g_dst_view, g_dst, IMG_W, IMG_H, 3, AERIAL_PIXEL_FORMAT_RGB32F);
  view(&g_depth_view, g_depth, IMG_W, IMG_H, 1, AERIAL_PIXEL_FORMAT_R32F);
  f = fopen(g_calib, "w");
  if (!f) return 0;
  fputs(
      "%YAML:1.0\n---\nK: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
      "   data: [ 30., 0., 24., 0., 31., 24., 0., 0., 1. ]\n"
      "D: !!opencv-matrix\n   rows: 4\n   cols: 1\n   dt: d\n   data: [ 0.1, 0.01, 0.0, 0.0 ]\n",
      f);
  fclose(f);
  return 1;
}

int main(void) {
  int u, s, probed = 0;
  setvbuf(stdout, NULL, _IONBF, 0);
  if (!setup()) {
    fprintf(stderr, "set-up failed: %s\n", aerial_last_error());
    return 1;
  }
  for (s = 0; s < AERIAL_PROBE_STRUCT_COUNT; ++s) {
    unsigned char tmp[4096];
    if (aerial_probe_structs[s].size + SLACK > sizeof tmp)
      FAIL("%s: sizeof %zu, the probe's buffers hold 4096", aerial_probe_structs[s].name,
           aerial_probe_structs[s].size);
    else if (!base_content(aerial_probe_structs[s].name, tmp))
      FAIL("%s: the probe knows no valid content for it (base_content)",
           aerial_probe_structs[s].name);
  }
  for (u = 0; u < AERIAL_PROBE_USE_COUNT; ++u) {
    char fn[128], sname[128], role[16];
    int param;
    const aerial_probe_struct* S;
    const size_t n = strlen(aerial_probe_uses[u]);
    char* p;
    char line[400];
    if (n >= sizeof line) continue;
    memcpy(line, aerial_probe_uses[u], n + 1);
    for (p = line; *p; ++p)
      if (*p == ':') *p = ' ';
    if (sscanf(line, "%127s %d %127s %15s", fn, &param, sname, role) != 4 ||
        !(S = find_struct(sname))) {
      FAIL("cannot read use %s", aerial_probe_uses[u]);
      continue;
    }
    if (strlen(fn) > 9 && !strcmp(fn + strlen(fn) - 9, "_defaults")) {
      probe_initialiser(S, fn);
    } else if (!strcmp(role, "value")) {
      FAIL("%s passes %s by value: an extensible struct cannot grow there", fn, sname);
    } else {
      probe_use(S, fn, param, !strcmp(role, "in"));
    }
    ++probed;
  }
  remove(g_calib);
  aerial_camera_profile_destroy(g_profile);
  aerial_context_destroy(g_ctx);
  if (failures) {
    fprintf(stderr, "struct_size probe: %d failure(s)\n", failures);
    return 1;
  }
  printf(
      "struct_size probe: %d structs, %d entry-point parameters, struct_size 0 to sizeof + 8: "
      "statuses below the first version and above sizeof, whole fields inside the size, inputs "
      "untouched\n",
      AERIAL_PROBE_STRUCT_COUNT, probed);
  return 0;
}
#endif
