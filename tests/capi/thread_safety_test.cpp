// Thread safety of the C ABI (docs/conventions.md "Thread safety"):
//  - every function the table there marks thread-safe is called from several threads at once, on
//    shared inputs (one context, one image, one sky), and each call gives what it gives on one
//    thread; the table lists every function of the header, and each thread-safe one has a call
//    here;
//  - a tracker or a video used from a second thread while a call on it runs: that call gets
//    AERIAL_ERROR_BUSY and a message, nothing crashes, the handle keeps working;
//  - a context changed while in use (or used while being changed): AERIAL_ERROR_BUSY.
// .ci/tsan.sh runs this program under ThreadSanitizer.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "aerial/aerial.h"
#include "tests/capi/owned_image.hpp"

namespace {

constexpr int kThreads = 4;
constexpr int kRounds = 3;
const aerial_direction kSun{0.7, 2.3};

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The shared inputs: a context, a rendered float sky, a scene and its depth, files to read.
struct Fixture {
  aerial_context* ctx = nullptr;
  std::vector<float> sky, scene, depth;
  aerial_image_view sky_view{}, scene_view{}, depth_view{};
  aerial_projection proj{};
  aerial_atmosphere atm{};
  TestImage owned;  // an aerial_image read by several threads (borrow)
  std::string dir, exr, calib, frames, profile;
  aerial_camera_profile* shared_profile = nullptr;

  Fixture() {
    aerial_context_create(nullptr, &ctx);
    const int n = 96;
    sky.assign(n * n * 3, 0.0f);
    sky_view = {
        sky.data(), n, n, n * 12, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR};
    aerial_projection_defaults(&proj);
    proj.width = proj.height = n;
    aerial_sky_render_desc d;
    aerial_sky_render_desc_defaults(&d);
    d.turbidity = 3.0;
    d.sun = kSun;
    aerial_sky_render(&d, &sky_view, nullptr);
    scene.assign(32 * 24 * 3, 0.3f);
    depth.assign(32 * 24, 0.0f);
    for (int i = 0; i < 32 * 24; ++i) depth[i] = 50.0f * i;
    scene_view = {
        scene.data(), 32, 24, 32 * 12, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR};
    depth_view = {
        depth.data(), 32, 24, 32 * 4, AERIAL_PIXEL_FORMAT_R32F, AERIAL_TRANSFER_FUNCTION_LINEAR};
    aerial_atmosphere_defaults(&atm);
    atm.turbidity = 3.0;
    dir = ::testing::TempDir() + "/aerial_thread_safety";
    std::string cmd = "mkdir -p '" + dir + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    exr = dir + "/scene.exr";
    aerial_image_save(exr.c_str(), &scene_view, nullptr);
    for (int k = 0; k < 2; ++k)
      aerial_image_save((dir + "/frame_" + std::to_string(k) + ".exr").c_str(), &scene_view,
                        nullptr);
    frames = dir + "/frame_*.exr";
    calib = dir + "/calib.yaml";
    std::ofstream(calib) << "%YAML:1.0\n---\nK: !!opencv-matrix\n   rows: 3\n   cols: 3\n"
                            "   dt: d\n   data: [ 30., 0., 48., 0., 31., 48., 0., 0., 1. ]\n"
                            "D: !!opencv-matrix\n   rows: 4\n   cols: 1\n   dt: d\n"
                            "   data: [ 0.1, 0.01, 0.0, 0.0 ]\n";
    owned.create(8, 8, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_TRANSFER_FUNCTION_SRGB);
    profile = dir + "/profile.json";
    std::ofstream(profile) << R"({"aerial_camera_profile": 1, "name": "shared",
        "sensitivity": "srgb", "response": {"kind": "table", "inverse": [[0, 0.2, 1],
        [0, 0.3, 1], [0, 0.4, 1]]}, "vignetting": {"center_px": [48, 48], "radius_px": 48,
        "coefficients": [-0.2]}, "geometry": {"kind": "fisheye-equidistant", "width": 96,
        "height": 96}})";
    aerial_camera_profile_load(ctx, profile.c_str(), &shared_profile);
  }
  ~Fixture() {
    aerial_camera_profile_destroy(shared_profile);
    aerial_context_destroy(ctx);
  }
};

Fixture& fx() {
  static Fixture f;
  return f;
}

// A call's outcome as text: the status and what it wrote (compared between threads).
struct Out {
  std::ostringstream s;
  Out& st(aerial_status v) {
    s << "status " << v << ";";
    return *this;
  }
  template <typename T>
  Out& v(const T& x) {
    s << x << ";";
    return *this;
  }
  Out& d(const double* p, int n) {
    char b[32];
    for (int i = 0; i < n; ++i) {
      std::snprintf(b, sizeof b, "%.17g,", p[i]);
      s << b;
    }
    return *this;
  }
  Out& str(const char* p) {
    s << (p ? p : "(null)") << ";";
    return *this;
  }
  std::string text() const { return s.str(); }
};

using Call = std::function<std::string(int thread)>;

std::map<std::string, Call> thread_safe_calls() {
  Fixture& f = fx();
  std::map<std::string, Call> c;
  auto name_pair = [&](const char* name_fn, const char* (*name)(int32_t),
                       aerial_status (*from)(const char*, int32_t*), int n) {
    c[name_fn] = [=](int) {
      Out o;
      for (int v = -1; v <= n; ++v) o.str(name(v));
      return o.text();
    };
    std::string from_fn = std::string(name_fn);
    from_fn.replace(from_fn.size() - 5, 5, "_from_name");
    c[from_fn] = [=](int) {
      Out o;
      for (int v = 0; v < n; ++v) {
        int32_t got = -1;
        o.st(from(name(v), &got)).v(got);
      }
      int32_t got = -1;
      return o.st(from("no such name", &got)).v(got).text();
    };
  };
  name_pair("aerial_status_name", aerial_status_name, aerial_status_from_name, 13);
  name_pair("aerial_scattering_model_name", aerial_scattering_model_name,
            aerial_scattering_model_from_name, 3);
  name_pair("aerial_weather_class_name", aerial_weather_class_name, aerial_weather_class_from_name,
            6);
  name_pair("aerial_sky_model_name", aerial_sky_model_name, aerial_sky_model_from_name, 2);
  name_pair("aerial_lut_layout_name", aerial_lut_layout_name, aerial_lut_layout_from_name, 3);
  name_pair("aerial_texel_format_name", aerial_texel_format_name, aerial_texel_format_from_name, 2);
  name_pair("aerial_lut_row_order_name", aerial_lut_row_order_name, aerial_lut_row_order_from_name,
            2);
  name_pair("aerial_pixel_format_name", aerial_pixel_format_name, aerial_pixel_format_from_name, 7);
  name_pair("aerial_transfer_function_name", aerial_transfer_function_name,
            aerial_transfer_function_from_name, 2);
  name_pair("aerial_exr_compression_name", aerial_exr_compression_name,
            aerial_exr_compression_from_name, 5);
  name_pair("aerial_projection_kind_name", aerial_projection_kind_name,
            aerial_projection_kind_from_name, 4);
  name_pair("aerial_robust_mode_name", aerial_robust_mode_name, aerial_robust_mode_from_name, 3);
  name_pair("aerial_response_kind_name", aerial_response_kind_name, aerial_response_kind_from_name,
            4);
  name_pair("aerial_response_mode_name", aerial_response_mode_name, aerial_response_mode_from_name,
            3);
  name_pair("aerial_termination_name", aerial_termination_name, aerial_termination_from_name, 3);

  c["aerial_last_error"] = [](int) {  // thread-local: each thread sees its own failure
    aerial_status_from_name("no such status", nullptr);
    return std::string(aerial_last_error());
  };
  c["aerial_abi_version"] = [](int) { return std::to_string(aerial_abi_version()); };
  c["aerial_version_string"] = [](int) { return std::string(aerial_version_string()); };
  c["aerial_version_number"] = [](int) { return std::to_string(aerial_version_number()); };
  c["aerial_pixel_format_bytes"] = [](int) {
    Out o;
    for (int v = -1; v <= 7; ++v) o.v(aerial_pixel_format_bytes(v));
    return o.text();
  };
  c["aerial_capture_available"] = [](int) { return std::to_string(aerial_capture_available()); };

#define DEFAULTS(T, fn)             \
  c[#fn] = [](int) {                \
    T x;                            \
    const aerial_status s = fn(&x); \
    Out o;                          \
    o.st(s).v(x.struct_size);       \
    return o.text();                \
  };
  DEFAULTS(aerial_atmosphere, aerial_atmosphere_defaults)
  DEFAULTS(aerial_context_options, aerial_context_options_defaults)
  DEFAULTS(aerial_lut_desc, aerial_lut_desc_defaults)
  DEFAULTS(aerial_image_save_options, aerial_image_save_options_defaults)
  DEFAULTS(aerial_projection, aerial_projection_defaults)
  DEFAULTS(aerial_sun_fit_options, aerial_sun_fit_options_defaults)
  DEFAULTS(aerial_sun_fit_result, aerial_sun_fit_result_defaults)
  DEFAULTS(aerial_sun_query, aerial_sun_query_defaults)
  DEFAULTS(aerial_sun_position, aerial_sun_position_defaults)
  DEFAULTS(aerial_estimate_options, aerial_estimate_options_defaults)
  DEFAULTS(aerial_estimate_result, aerial_estimate_result_defaults)
  DEFAULTS(aerial_tracker_options, aerial_tracker_options_defaults)
  DEFAULTS(aerial_tracker_result, aerial_tracker_result_defaults)
  DEFAULTS(aerial_sky_render_desc, aerial_sky_render_desc_defaults)
  DEFAULTS(aerial_render_options, aerial_render_options_defaults)
  DEFAULTS(aerial_render_report, aerial_render_report_defaults)
  DEFAULTS(aerial_sky_mask_options, aerial_sky_mask_options_defaults)
#undef DEFAULTS

  c["aerial_atmosphere_scattering_coefficients"] = [&f](int) {
    double r = 0, m = 0;
    Out o;
    return o.st(aerial_atmosphere_scattering_coefficients(&f.atm, 550, &r, &m))
        .d(&r, 1)
        .d(&m, 1)
        .text();
  };
  c["aerial_visibility_from_turbidity"] = [&f](int) {
    double v = 0;
    Out o;
    return o.st(aerial_visibility_from_turbidity(&f.atm, &v)).d(&v, 1).text();
  };
  c["aerial_turbidity_from_visibility"] = [&f](int) {
    double t = 0;
    Out o;
    return o.st(aerial_turbidity_from_visibility(&f.atm, 20000, &t)).d(&t, 1).text();
  };
  c["aerial_atmosphere_weather_class"] = [&f](int) {
    int32_t w = -1;
    Out o;
    return o.st(aerial_atmosphere_weather_class(&f.atm, &w)).v(w).text();
  };
  c["aerial_sky_luminance_ratio"] = [](int) {
    double r = 0;
    Out o;
    return o.st(aerial_sky_luminance_ratio(3, kSun, {0.5, 1.0}, {0, 0}, &r)).d(&r, 1).text();
  };
  c["aerial_sky_xyY"] = [](int) {
    double x[3];
    Out o;
    return o.st(aerial_sky_xyY(3, kSun, {0.5, 1.0}, x)).d(x, 3).text();
  };
  c["aerial_sky_zenith_xyY"] = [](int) {
    double x[3];
    Out o;
    return o.st(aerial_sky_zenith_xyY(3, 0.7, x)).d(x, 3).text();
  };
  c["aerial_sky_hosek_wilkie_xyz"] = [](int) {
    double x[3];
    Out o;
    return o.st(aerial_sky_hosek_wilkie_xyz(4, 0.2, 0.8, 0.5, 0.9, x)).d(x, 3).text();
  };
  c["aerial_attenuation_turbidity_from_hosek_wilkie"] = [](int) {
    double t = 0;
    Out o;
    return o.st(aerial_attenuation_turbidity_from_hosek_wilkie(4, 0.2, 0.7, &t)).d(&t, 1).text();
  };
  c["aerial_context_create"] = [](int) {
    aerial_context* x = nullptr;
    const aerial_status s = aerial_context_create(nullptr, &x);
    char name[64] = "";
    aerial_context_camera_name(x, name, sizeof name);
    aerial_context_destroy(x);
    Out o;
    return o.st(s).str(name).text();
  };
  c["aerial_context_max_image_pixels"] = [&f](int) {
    int64_t n = 0;
    Out o;
    return o.st(aerial_context_max_image_pixels(f.ctx, &n)).v(n).text();
  };
  c["aerial_context_camera_name"] = [&f](int) {
    char name[64] = "";
    Out o;
    return o.st(aerial_context_camera_name(f.ctx, name, sizeof name)).str(name).text();
  };
  c["aerial_camera_count"] = [](int) {
    int64_t n = 0;
    Out o;
    return o.st(aerial_camera_count(&n)).v(n).text();
  };
  // one profile read by every thread (loaded by several at once too)
  c["aerial_camera_profile_load"] = [&f](int) {
    aerial_camera_profile* p = nullptr;
    Out o;
    o.st(aerial_camera_profile_load(f.ctx, f.profile.c_str(), &p));
    aerial_camera_profile_info info;
    info.struct_size = sizeof info;
    o.st(aerial_camera_profile_describe(p, &info)).v(info.response_table_count);
    aerial_camera_profile_destroy(p);
    return o.text();
  };
  c["aerial_camera_profile_from_json"] = [](int) {
    const std::string text = R"({"aerial_camera_profile": 1, "response": {"kind": "srgb"}})";
    aerial_camera_profile* p = nullptr;
    Out o;
    o.st(aerial_camera_profile_from_json(text.data(), static_cast<int64_t>(text.size()), &p));
    aerial_camera_profile_destroy(p);
    return o.text();
  };
  c["aerial_camera_profile_describe"] = [&f](int) {
    aerial_camera_profile_info info;
    info.struct_size = sizeof info;
    Out o;
    o.st(aerial_camera_profile_describe(f.shared_profile, &info))
        .v(info.response_kind)
        .d(info.response_table_green, 3)
        .d(info.vignetting_coefficients, 3);
    return o.text();
  };
  c["aerial_camera_profile_name"] = [&f](int) {
    char name[64];
    Out o;
    return o.st(aerial_camera_profile_name(f.shared_profile, name, sizeof name)).str(name).text();
  };
  c["aerial_camera_profile_sensitivity"] = [&f](int) {
    char name[64];
    Out o;
    return o.st(aerial_camera_profile_sensitivity(f.shared_profile, name, sizeof name))
        .str(name)
        .text();
  };
  c["aerial_camera_profile_projection"] = [&f](int) {
    aerial_projection p;
    aerial_projection_defaults(&p);
    Out o;
    return o.st(aerial_camera_profile_projection(f.shared_profile, &p)).v(p.kind).v(p.width).text();
  };
  c["aerial_camera_profile_linear_rgb"] = [&f](int) {
    double rgb[3] = {0, 0, 0};
    int32_t clipped = -1;
    Out o;
    return o
        .st(aerial_camera_profile_linear_rgb(f.shared_profile, &f.sky_view, 40, 50, rgb, &clipped))
        .d(rgb, 3)
        .v(clipped)
        .text();
  };
  c["aerial_camera_describe"] = [](int) {
    aerial_camera_info info;
    info.struct_size = sizeof info;
    Out o;
    return o.st(aerial_camera_describe(1, &info)).str(info.name).text();
  };
  auto gamma = [&f](aerial_status (*fn)(const aerial_context*, const aerial_atmosphere*, double,
                                        const double*, int64_t, double*)) {
    return [&f, fn](int) {
      const double s[3] = {100, 5000, 50000};
      double g[9];
      Out o;
      return o.st(fn(f.ctx, &f.atm, 0.1, s, 3, g)).d(g, 9).text();
    };
  };
  c["aerial_attenuation_compute"] = gamma(aerial_attenuation_compute);
  c["aerial_attenuation_compute_reference"] = gamma(aerial_attenuation_compute_reference);
  c["aerial_lut_size_bytes"] = [](int) {
    aerial_lut_desc d;
    aerial_lut_desc_defaults(&d);
    uint64_t n = 0;
    Out o;
    return o.st(aerial_lut_size_bytes(&d, &n)).v(n).text();
  };
  c["aerial_lut_fill"] = [&f](int) {
    aerial_lut_desc d;
    aerial_lut_desc_defaults(&d);
    d.width = 32;
    std::vector<float> t(32 * 4);
    Out o;
    o.st(aerial_lut_fill(f.ctx, &f.atm, &d, t.data(), t.size() * 4));
    for (float x : t) o.v(x);
    return o.text();
  };
  c["aerial_lut_texel_to_params"] = [](int) {
    aerial_lut_desc d;
    aerial_lut_desc_defaults(&d);
    d.layout = AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY;
    double s = 0, p = 0;
    Out o;
    return o.st(aerial_lut_texel_to_params(&d, 10.5, 3.0, &s, &p)).d(&s, 1).d(&p, 1).text();
  };
  c["aerial_lut_params_to_uv"] = [](int) {
    aerial_lut_desc d;
    aerial_lut_desc_defaults(&d);
    double u = 0, v = 0;
    Out o;
    return o.st(aerial_lut_params_to_uv(&d, 1234, 3, &u, &v)).d(&u, 1).d(&v, 1).text();
  };
  c["aerial_lut_write_exr"] = [&f](int t) {  // each thread its own file
    aerial_lut_desc d;
    aerial_lut_desc_defaults(&d);
    d.width = 8;
    std::vector<float> tex(8 * 4, 0.5f);
    const std::string p = f.dir + "/lut_" + std::to_string(t) + ".exr";
    Out o;
    o.st(aerial_lut_write_exr(&d, tex.data(), p.c_str()));
    std::remove(p.c_str());
    return o.text();
  };
  c["aerial_image_create"] = [](int) {
    TestImage i;
    Out o;
    o.st(i.create(5, 4, AERIAL_PIXEL_FORMAT_RGBA8, AERIAL_TRANSFER_FUNCTION_SRGB));
    return o.v(i.view.width).v(i.view.stride_bytes).text();
  };
  c["aerial_image_load"] = [&f](int) {
    TestImage i;
    Out o;
    o.st(i.load(f.ctx, f.exr.c_str())).v(i.view.width).v(i.view.format);
    return o.v(i.view.data ? static_cast<const float*>(i.view.data)[7] : -1.0f).text();
  };
  c["aerial_image_borrow"] = [&f](int) {  // one image, several threads
    aerial_image_view v{};
    Out o;
    return o.st(aerial_image_borrow(f.owned.image, &v)).v(v.data == f.owned.view.data).text();
  };
  c["aerial_image_save"] = [&f](int t) {
    const std::string p = f.dir + "/save_" + std::to_string(t) + ".exr";
    Out o;
    o.st(aerial_image_save(p.c_str(), &f.scene_view, nullptr));
    std::remove(p.c_str());
    return o.text();
  };
  c["aerial_capture_camera_count"] = [](int) {
    int64_t n = -1;
    const aerial_status s = aerial_capture_camera_count(&n);
    Out o;
    return o.st(s).v(s == AERIAL_OK ? n : -1).text();
  };
  c["aerial_capture_camera_id"] = [](int) {
    char id[8];
    Out o;
    return o.st(aerial_capture_camera_id(1000000, id, sizeof id)).text();  // no such camera
  };
  c["aerial_capture_frame"] = [](int) {
    aerial_image* i = nullptr;
    Out o;
    o.st(aerial_capture_frame(1000000, 10, &i)).v(i == nullptr);  // no such camera
    aerial_image_destroy(i);
    return o.text();
  };
  c["aerial_projection_load_calibration"] = [&f](int) {
    aerial_projection p;
    aerial_projection_defaults(&p);
    Out o;
    return o.st(aerial_projection_load_calibration(&p, f.calib.c_str()))
        .v(p.kind)
        .d(p.camera_matrix, 9)
        .text();
  };
  c["aerial_projection_pixel_to_direction"] = [&f](int) {
    aerial_direction d{};
    int32_t valid = 0;
    Out o;
    return o.st(aerial_projection_pixel_to_direction(&f.proj, 30.5, 40.5, &d, &valid))
        .v(valid)
        .d(&d.zenith_rad, 1)
        .text();
  };
  c["aerial_projection_direction_to_pixel"] = [&f](int) {
    double x = 0, y = 0;
    int32_t valid = 0;
    Out o;
    return o.st(aerial_projection_direction_to_pixel(&f.proj, kSun, &x, &y, &valid))
        .d(&x, 1)
        .d(&y, 1)
        .text();
  };
  c["aerial_sun_position_compute"] = [](int) {
    aerial_sun_query q;
    aerial_sun_query_defaults(&q);
    q.unix_time_s = 1369669500;
    q.latitude_deg = 35.7;
    q.longitude_deg = 139.7;
    aerial_sun_position p;
    aerial_sun_position_defaults(&p);
    Out o;
    return o.st(aerial_sun_position_compute(&q, &p)).d(&p.zenith_rad, 1).text();
  };
  c["aerial_projection_fit_to_sun"] = [&f](int) {
    // suns of a Tokyo morning, every 30 minutes, through the fixture's projection
    std::vector<aerial_sun_fix> fixes;
    for (int k = 0; k < 6; ++k) {
      aerial_sun_query q;
      aerial_sun_query_defaults(&q);
      q.unix_time_s = 1369641600 + 1800.0 * k;
      q.latitude_deg = 35.7;
      q.longitude_deg = 139.7;
      aerial_sun_position p;
      aerial_sun_position_defaults(&p);
      aerial_sun_position_compute(&q, &p);
      aerial_sun_fix x{q.unix_time_s, 0, 0};
      int32_t valid = 0;
      aerial_projection_direction_to_pixel(&f.proj, {p.apparent_zenith_rad, p.azimuth_rad}, &x.x,
                                           &x.y, &valid);
      fixes.push_back(x);
    }
    aerial_sun_fit_options so;
    aerial_sun_fit_options_defaults(&so);
    so.latitude_deg = 35.7;
    so.longitude_deg = 139.7;
    so.width = f.proj.width;
    so.height = f.proj.height;
    aerial_projection fitted;
    aerial_projection_defaults(&fitted);
    aerial_sun_fit_result r;
    aerial_sun_fit_result_defaults(&r);
    Out o;
    return o.st(aerial_projection_fit_to_sun(fixes.data(), 6, &so, &fitted, &r))
        .d(&fitted.north_rad, 1)
        .d(&r.rms_px, 1)
        .text();
  };
  c["aerial_utc_parse"] = [](int) {
    double t = 0;
    Out o;
    return o.st(aerial_utc_parse("2013-05-27T15:45:00Z", &t)).d(&t, 1).text();
  };
  c["aerial_sun_detect"] = [&f](int) {
    aerial_direction d{};
    double conf = 0;
    Out o;
    return o.st(aerial_sun_detect(&f.sky_view, &f.proj, &d, &conf)).d(&conf, 1).text();
  };
  c["aerial_turbidity_estimate"] = [&f](int) {
    aerial_estimate_result r;
    aerial_estimate_result_defaults(&r);
    Out o;
    return o.st(aerial_turbidity_estimate(&f.sky_view, &f.proj, kSun, nullptr, &r))
        .d(&r.turbidity, 1)
        .v(r.samples_used)
        .text();
  };
  c["aerial_turbidity_estimate_samples"] = [](int) {
    std::vector<aerial_direction> dirs;
    std::vector<double> lum;
    for (int i = 0; i < 40; ++i) {
      dirs.push_back({0.2 + 0.03 * i, 0.37 * i});
      double y = 0;
      aerial_sky_luminance_ratio(3.0, kSun, dirs.back(), {0, 0}, &y);
      lum.push_back(y);
    }
    aerial_estimate_result r;
    aerial_estimate_result_defaults(&r);
    Out o;
    return o.st(aerial_turbidity_estimate_samples(dirs.data(), lum.data(), 40, kSun, nullptr, &r))
        .d(&r.turbidity, 1)
        .text();
  };
  c["aerial_sky_mask_compute"] = [&f](int) {
    std::vector<unsigned char> m(96 * 96);
    const aerial_image_view mv = {
        m.data(), 96, 96, 96, AERIAL_PIXEL_FORMAT_R8, AERIAL_TRANSFER_FUNCTION_LINEAR};
    aerial_image_view out = mv;
    Out o;
    o.st(aerial_sky_mask_compute(&f.sky_view, 1, &f.proj, nullptr, &out));
    long sky = 0;
    for (unsigned char v : m) sky += v != 0;
    return o.v(sky).text();
  };
  c["aerial_airlight_estimate"] = [&f](int) {
    double a[3];
    Out o;
    return o.st(aerial_airlight_estimate(&f.sky_view, &f.proj, 0.2, 95, a)).d(a, 3).text();
  };
  c["aerial_airlight_ring_estimate"] = [&f](int) {
    float ring[12];
    Out o;
    o.st(aerial_airlight_ring_estimate(&f.sky_view, &f.proj, 0.2, 95, 4, ring));
    for (float x : ring) o.v(x);
    return o.text();
  };
  c["aerial_tracker_create"] = [&f](int) {
    aerial_tracker* t = nullptr;
    const aerial_status s = aerial_tracker_create(f.ctx, nullptr, &t);
    aerial_tracker_result r;
    aerial_tracker_result_defaults(&r);
    const aerial_status u =
        aerial_tracker_update(t, &f.sky_view, &f.proj, kSun, 0, nullptr, &r, nullptr);
    aerial_tracker_destroy(t);
    Out o;
    return o.st(s).st(u).d(&r.turbidity, 1).text();
  };
  c["aerial_video_open"] = [&f](int) {
    aerial_video* v = nullptr;
    const aerial_status s = aerial_video_open(f.ctx, f.frames.c_str(), &v);
    aerial_image* i = nullptr;
    int32_t has = 0;
    const aerial_status r = aerial_video_read(v, &i, &has);
    aerial_image_destroy(i);
    aerial_video_destroy(v);
    Out o;
    return o.st(s).st(r).v(has).text();
  };
  c["aerial_sky_render"] = [](int) {
    std::vector<float> px(24 * 24 * 3);
    aerial_image_view v{
        px.data(), 24, 24, 24 * 12, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR};
    aerial_sky_render_desc d;
    aerial_sky_render_desc_defaults(&d);
    double lmax = 0;
    Out o;
    o.st(aerial_sky_render(&d, &v, &lmax)).d(&lmax, 1);
    for (int i = 0; i < 24 * 24 * 3; i += 97) o.v(px[i]);
    return o.text();
  };
  auto render = [&f](int kind) {
    return [&f, kind](int) {
      std::vector<float> out(f.scene.size());
      aerial_image_view dst = f.scene_view;
      dst.data = out.data();
      aerial_atmosphere to = f.atm;
      to.turbidity = 6.0;
      aerial_render_report rep;
      aerial_render_report_defaults(&rep);
      const aerial_status s = kind == 0 ? aerial_render_apply(f.ctx, &f.atm, &f.scene_view,
                                                              &f.depth_view, &dst, nullptr, &rep)
                              : kind == 1
                                  ? aerial_render_remove(f.ctx, &f.atm, &f.scene_view,
                                                         &f.depth_view, &dst, nullptr, &rep)
                                  : aerial_render_transfer(f.ctx, &f.atm, &to, &f.scene_view,
                                                           &f.depth_view, &dst, nullptr, &rep);
      Out o;
      o.st(s).v(rep.pixels_processed);
      for (std::size_t i = 0; i < out.size(); i += 31) o.v(out[i]);
      return o.text();
    };
  };
  c["aerial_render_apply"] = render(0);
  c["aerial_render_remove"] = render(1);
  c["aerial_render_transfer"] = render(2);
  return c;
}

// The docs/conventions.md table: function → its thread-safety class.
std::map<std::string, std::string> documented() {
  const std::string doc = read_file(std::string(AERIAL_SOURCE_DIR) + "/docs/conventions.md");
  std::map<std::string, std::string> out;
  const std::regex row(R"(\| `(aerial_[A-Za-z0-9_]+)` \| ([^|]+) \|)");
  for (auto it = std::sregex_iterator(doc.begin(), doc.end(), row); it != std::sregex_iterator();
       ++it)
    out[(*it)[1]] = std::regex_replace(std::string((*it)[2]), std::regex("\\s+$"), "");
  return out;
}

std::set<std::string> header_functions() {
  const std::string h = read_file(std::string(AERIAL_SOURCE_DIR) + "/capi/include/aerial/aerial.h");
  std::set<std::string> out;
  const std::regex decl(R"(AERIAL_API[^;(]*\b(aerial_[A-Za-z0-9_]+)\()");
  for (auto it = std::sregex_iterator(h.begin(), h.end(), decl); it != std::sregex_iterator(); ++it)
    out.insert((*it)[1]);
  return out;
}

}  // namespace

TEST(ThreadSafety, TheTableListsEveryFunctionAndEachThreadSafeOneIsCalled) {
  const auto doc = documented();
  const auto header = header_functions();
  const auto calls = thread_safe_calls();
  ASSERT_GT(header.size(), 90u);
  const std::set<std::string> classes = {"thread-safe", "one thread per handle, BUSY on misuse",
                                         "one thread per handle (destroy)", "changes the context"};
  for (const auto& f : header) {
    const auto d = doc.find(f);
    if (d == doc.end()) {
      ADD_FAILURE() << f << " is not in docs/conventions.md's thread-safety table";
      continue;
    }
    EXPECT_TRUE(classes.count(d->second)) << f << ": unknown class '" << d->second << "'";
    if (d->second == "thread-safe")
      EXPECT_TRUE(calls.count(f)) << f
                                  << " is documented thread-safe but has no concurrent call here";
  }
  for (const auto& d : doc)
    EXPECT_TRUE(header.count(d.first)) << d.first << " is in the table but not in aerial.h";
  for (const auto& c : calls)
    EXPECT_EQ(doc.count(c.first) ? doc.at(c.first) : "", "thread-safe")
        << c.first << " is called concurrently here but not documented thread-safe";
}

TEST(ThreadSafety, ThreadSafeFunctionsGiveTheSameResultsFromSeveralThreadsAtOnce) {
  const auto calls = thread_safe_calls();
  std::map<std::string, std::string> reference;
  for (const auto& c : calls) reference[c.first] = c.second(0);
  // Every thread runs every call, each starting at a different one, so that different calls and
  // the same call overlap.
  std::vector<std::string> names;
  for (const auto& c : calls) names.push_back(c.first);
  std::vector<std::vector<std::string>> mismatches(kThreads);
  std::atomic<int> ready{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      ++ready;
      while (ready.load() < kThreads) std::this_thread::yield();
      for (int round = 0; round < kRounds; ++round)
        for (std::size_t k = 0; k < names.size(); ++k) {
          const std::string& n = names[(k + t * names.size() / kThreads) % names.size()];
          const std::string got = calls.at(n)(t + 1);
          if (got != reference.at(n)) mismatches[t].push_back(n + ": " + got);
        }
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t)
    for (const auto& m : mismatches[t]) ADD_FAILURE() << "thread " << t << ": " << m;
  std::printf("%zu thread-safe functions, %d threads × %d rounds each\n", names.size(), kThreads,
              kRounds);
}

namespace {

// Runs `busy_call` on a second thread while the first runs `long_call` repeatedly, until the two
// saw AERIAL_ERROR_BUSY three times between them (or 20 s passed). Returns how many BUSY they saw;
// every other status of either must be one of `allowed`.
int drive_two_threads(const std::function<aerial_status()>& long_call,
                      const std::function<aerial_status()>& busy_call,
                      const std::set<aerial_status>& allowed, const char* what) {
  std::atomic<bool> stop{false};
  std::atomic<int> busy_seen{0}, first_busy{0};
  std::vector<std::string> bad;
  std::mutex bad_mutex;
  auto check = [&](aerial_status s, const char* who) {
    if (s == AERIAL_ERROR_BUSY) {
      const std::string msg = aerial_last_error();
      if (msg.find("in use by another thread") == std::string::npos &&
          msg.find("being changed by another thread") == std::string::npos) {
        std::lock_guard<std::mutex> l(bad_mutex);
        bad.push_back(std::string(who) + ": BUSY without its message: " + msg);
      }
      return true;
    }
    if (!allowed.count(s)) {
      std::lock_guard<std::mutex> l(bad_mutex);
      bad.push_back(std::string(who) + ": status " + aerial_status_name(s) + ": " +
                    aerial_last_error());
    }
    return false;
  };
  std::thread first([&] {
    while (!stop.load()) {
      if (check(long_call(), "first")) ++first_busy;
    }
  });
  const auto t0 = std::chrono::steady_clock::now();
  // Which of the two threads finds the handle in use is the scheduler's choice (a fast second call
  // in a tight loop can hold the flag whenever the first one starts): a collision seen by either
  // counts.
  while (busy_seen.load() + first_busy.load() < 3 &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20)) {
    if (check(busy_call(), "second")) ++busy_seen;
  }
  stop = true;
  first.join();
  for (const auto& b : bad) ADD_FAILURE() << what << ": " << b;
  std::printf("%s: the second thread got AERIAL_ERROR_BUSY %d times, the first %d\n", what,
              busy_seen.load(), first_busy.load());
  return busy_seen.load() + first_busy.load();
}

}  // namespace

TEST(ThreadSafety, ASecondThreadOnOneTrackerGetsBusy) {
  Fixture& f = fx();
  // A large frame and many samples: each update takes long enough to be caught.
  const int n = 384;
  std::vector<float> px(n * n * 3);
  aerial_image_view frame{
      px.data(), n, n, n * 12, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR};
  aerial_projection proj;
  aerial_projection_defaults(&proj);
  proj.width = proj.height = n;
  aerial_sky_render_desc d;
  aerial_sky_render_desc_defaults(&d);
  d.turbidity = 3.0;
  d.sun = kSun;
  ASSERT_EQ(aerial_sky_render(&d, &frame, nullptr), AERIAL_OK);
  aerial_tracker_options to;
  aerial_tracker_options_defaults(&to);
  to.max_skip_s = 0;  // every frame estimated
  aerial_tracker* tr = nullptr;
  ASSERT_EQ(aerial_tracker_create(f.ctx, &to, &tr), AERIAL_OK);
  aerial_estimate_options eo;
  aerial_estimate_options_defaults(&eo);
  eo.sample_count = 20000;
  std::atomic<int> frame_no{0};
  auto update = [&] {
    aerial_tracker_result r;
    aerial_tracker_result_defaults(&r);
    return aerial_tracker_update(tr, &frame, &proj, kSun, 0.1 * frame_no++, &eo, &r, nullptr);
  };
  // an update against the atmosphere accessor, then against another update
  EXPECT_GT(drive_two_threads(
                update,
                [&] {
                  aerial_atmosphere a;
                  aerial_atmosphere_defaults(&a);
                  return aerial_tracker_atmosphere(tr, &a);
                },
                {AERIAL_OK, AERIAL_ERROR_NO_DATA}, "tracker: update / atmosphere"),
            0);
  EXPECT_GT(drive_two_threads(update, update, {AERIAL_OK, AERIAL_ERROR_INVALID_ARGUMENT},
                              "tracker: update / update"),
            0);
  // the tracker still works, on one thread
  aerial_tracker_result r;
  aerial_tracker_result_defaults(&r);
  EXPECT_EQ(aerial_tracker_update(tr, &frame, &proj, kSun, 1e6, &eo, &r, nullptr), AERIAL_OK)
      << aerial_last_error();
  EXPECT_NEAR(r.turbidity, 3.0, 0.1);
  aerial_tracker_destroy(tr);
}

TEST(ThreadSafety, ASecondThreadOnOneVideoGetsBusy) {
  Fixture& f = fx();
  // Frames large enough that each read (an EXR decode) takes a while.
  const int n = 512;
  std::vector<float> px(n * n * 4, 0.25f);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<float>(i % 1013) / 1013.0f;
  aerial_image_view v{
      px.data(), n, n, n * 16, AERIAL_PIXEL_FORMAT_RGBA32F, AERIAL_TRANSFER_FUNCTION_LINEAR};
  const int frames = 6;
  for (int k = 0; k < frames; ++k)
    ASSERT_EQ(
        aerial_image_save((f.dir + "/big_" + std::to_string(k) + ".exr").c_str(), &v, nullptr),
        AERIAL_OK)
        << aerial_last_error();
  const std::string pattern = f.dir + "/big_*.exr";
  int busy = 0;
  for (int attempt = 0; attempt < 20 && busy == 0; ++attempt) {
    aerial_video* video = nullptr;
    ASSERT_EQ(aerial_video_open(nullptr, pattern.c_str(), &video), AERIAL_OK);
    std::atomic<bool> done{false};
    std::atomic<int> read_ok{0};
    std::thread reader([&] {
      for (;;) {
        aerial_image* img = nullptr;
        int32_t has = 0;
        const aerial_status s = aerial_video_read(video, &img, &has);
        aerial_image_destroy(img);
        if (s == AERIAL_OK && !has) break;
        if (s == AERIAL_OK)
          ++read_ok;
        else if (s != AERIAL_ERROR_BUSY)
          ADD_FAILURE() << aerial_last_error();
      }
      done = true;
    });
    while (!done.load()) {
      double fps = -1;
      const aerial_status s = aerial_video_fps(video, &fps);
      if (s == AERIAL_ERROR_BUSY) {
        ++busy;
        EXPECT_NE(std::string(aerial_last_error()).find("video is in use by another thread"),
                  std::string::npos)
            << aerial_last_error();
      } else {
        EXPECT_EQ(s, AERIAL_OK) << aerial_last_error();
        EXPECT_EQ(fps, 0.0);  // an image sequence
      }
    }
    reader.join();
    EXPECT_EQ(read_ok.load(), frames);  // every frame read despite the second thread
    aerial_video_destroy(video);
  }
  EXPECT_GT(busy, 0);
  std::printf("video: fps from a second thread got AERIAL_ERROR_BUSY %d times\n", busy);
  for (int k = 0; k < frames; ++k)
    std::remove((f.dir + "/big_" + std::to_string(k) + ".exr").c_str());
}

// Four threads read one video at once: each read either gets its frame or AERIAL_ERROR_BUSY (a
// loser, which tries again); every frame comes out exactly once, and nothing is freed twice.
TEST(ThreadSafety, FourThreadsReadingOneVideoGetBusyOrTheirFrame) {
  Fixture& f = fx();
  const int n = 256, frames = 8;
  std::vector<float> px(n * n * 4);
  aerial_image_view v{
      px.data(), n, n, n * 16, AERIAL_PIXEL_FORMAT_RGBA32F, AERIAL_TRANSFER_FUNCTION_LINEAR};
  for (int k = 0; k < frames; ++k) {
    std::fill(px.begin(), px.end(), static_cast<float>(k));
    ASSERT_EQ(
        aerial_image_save((f.dir + "/four_" + std::to_string(k) + ".exr").c_str(), &v, nullptr),
        AERIAL_OK)
        << aerial_last_error();
  }
  aerial_video* video = nullptr;
  ASSERT_EQ(aerial_video_open(nullptr, (f.dir + "/four_*.exr").c_str(), &video), AERIAL_OK);
  std::mutex m;
  std::vector<int> seen;
  std::atomic<int> busy{0}, other{0};
  auto reader = [&] {
    for (;;) {
      aerial_image* img = nullptr;
      int32_t has = 0;
      const aerial_status s = aerial_video_read(video, &img, &has);
      if (s == AERIAL_ERROR_BUSY) {
        ++busy;
        continue;
      }
      if (s != AERIAL_OK) {
        ++other;
        return;
      }
      if (!has) return;
      aerial_image_view got;
      aerial_image_borrow(img, &got);
      {
        std::lock_guard<std::mutex> l(m);
        seen.push_back(static_cast<int>(static_cast<const float*>(got.data)[0]));
      }
      aerial_image_destroy(img);
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) threads.emplace_back(reader);
  for (auto& t : threads) t.join();
  EXPECT_EQ(aerial_video_destroy(video), AERIAL_OK);
  EXPECT_EQ(other.load(), 0);
  std::sort(seen.begin(), seen.end());
  std::vector<int> want(frames);
  for (int k = 0; k < frames; ++k) want[k] = k;
  EXPECT_EQ(seen, want);
  std::printf("video: four readers, %d BUSY answers to the losers\n", busy.load());
  for (int k = 0; k < frames; ++k)
    std::remove((f.dir + "/four_" + std::to_string(k) + ".exr").c_str());
}

TEST(ThreadSafety, ChangingAContextInUseGetsBusy) {
  aerial_context* ctx = nullptr;
  ASSERT_EQ(aerial_context_create(nullptr, &ctx), AERIAL_OK);
  const int w = 512, h = 256;
  std::vector<float> scene(w * h * 3, 0.4f), depth(w * h), out(w * h * 3);
  for (int i = 0; i < w * h; ++i) depth[i] = 10.0f * i;
  aerial_image_view src{
      scene.data(), w, h, w * 12, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR};
  aerial_image_view dv{
      depth.data(), w, h, w * 4, AERIAL_PIXEL_FORMAT_R32F, AERIAL_TRANSFER_FUNCTION_LINEAR};
  aerial_image_view dst{
      out.data(), w, h, w * 12, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR};
  aerial_render_options ro;
  aerial_render_options_defaults(&ro);
  ro.exact = 1;  // Γ per pixel: a long call
  ro.thread_count = 1;
  int k = 0;
  auto apply = [&] {
    aerial_atmosphere a;
    aerial_atmosphere_defaults(&a);
    a.turbidity = 2.0 + 0.001 * (k++ % 1000);
    return aerial_render_apply(ctx, &a, &src, &dv, &dst, &ro, nullptr);
  };
  EXPECT_GT(drive_two_threads(
                apply, [&] { return aerial_context_set_camera(ctx, "srgb"); }, {AERIAL_OK},
                "context: apply / set_camera"),
            0);
  // idle again: a change succeeds
  EXPECT_EQ(aerial_context_set_camera(ctx, "nikon-d5100"), AERIAL_OK) << aerial_last_error();
  aerial_context_destroy(ctx);
}

namespace {

// A destroy while a call on the handle runs on another thread: AERIAL_ERROR_BUSY with a message,
// the handle is not destroyed and the running call completes; once idle, the destroy succeeds.
// make() gives a fresh handle, long_call(h) one long call on it (run on a thread), probe(h) a call
// that is BUSY while long_call runs (so the destroy is tried only then). Tries up to 20 handles
// until one destroy meets a running call; returns how many did.
template <typename H>
int destroy_while_in_use(const std::function<H*()>& make,
                         const std::function<aerial_status(H*)>& long_call,
                         const std::function<aerial_status(H*)>& probe,
                         aerial_status (*destroy)(H*), const char* what) {
  int busy = 0;
  for (int attempt = 0; attempt < 20 && busy == 0; ++attempt) {
    H* h = make();
    if (!h) {
      ADD_FAILURE() << what << ": no handle: " << aerial_last_error();
      return busy;
    }
    std::atomic<bool> done{false};
    aerial_status worker = AERIAL_OK;
    std::string worker_error;
    std::thread t([&] {
      // BUSY while a probe holds the handle, before the long call began: tried again. (The destroy
      // comes only after a probe saw this call running, so it never meets a retry.)
      while ((worker = long_call(h)) == AERIAL_ERROR_BUSY) {
      }
      if (worker != AERIAL_OK) worker_error = aerial_last_error();
      done = true;
    });
    bool destroyed = false;
    while (!done.load()) {
      if (probe(h) != AERIAL_ERROR_BUSY) continue;
      const aerial_status s = destroy(h);
      if (s == AERIAL_ERROR_BUSY) {
        ++busy;
        EXPECT_NE(std::string(aerial_last_error()).find("not destroyed"), std::string::npos)
            << what << ": " << aerial_last_error();
      } else {
        EXPECT_EQ(s, AERIAL_OK) << what << ": " << aerial_last_error();
        destroyed = true;  // the long call had just returned
      }
      break;
    }
    t.join();
    EXPECT_EQ(worker, AERIAL_OK) << what << ": " << worker_error;
    if (!destroyed) EXPECT_EQ(destroy(h), AERIAL_OK) << what << ": " << aerial_last_error();
  }
  std::printf("%s: a destroy during a running call got AERIAL_ERROR_BUSY %d time(s)\n", what, busy);
  return busy;
}

}  // namespace

TEST(ThreadSafety, DestroyingATrackerVideoOrContextInUseGetsBusy) {
  Fixture& f = fx();
  // tracker: a long update (a large frame, many samples)
  const int n = 384;
  std::vector<float> px(n * n * 3);
  aerial_image_view frame{
      px.data(), n, n, n * 12, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR};
  aerial_projection proj;
  aerial_projection_defaults(&proj);
  proj.width = proj.height = n;
  aerial_sky_render_desc d;
  aerial_sky_render_desc_defaults(&d);
  d.turbidity = 3.0;
  d.sun = kSun;
  ASSERT_EQ(aerial_sky_render(&d, &frame, nullptr), AERIAL_OK);
  aerial_estimate_options eo;
  aerial_estimate_options_defaults(&eo);
  eo.sample_count = 20000;
  EXPECT_GT(destroy_while_in_use<aerial_tracker>(
                [&] {
                  aerial_tracker* t = nullptr;
                  aerial_tracker_create(f.ctx, nullptr, &t);
                  return t;
                },
                [&](aerial_tracker* t) {
                  aerial_tracker_result r;
                  aerial_tracker_result_defaults(&r);
                  return aerial_tracker_update(t, &frame, &proj, kSun, 0.0, &eo, &r, nullptr);
                },
                [](aerial_tracker* t) {
                  aerial_atmosphere a;
                  aerial_atmosphere_defaults(&a);
                  return aerial_tracker_atmosphere(t, &a);
                },
                aerial_tracker_destroy, "tracker"),
            0);

  // video: an image sequence of large EXR frames (each read decodes one)
  const int side = 1024;
  std::vector<float> big(side * side * 4);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<float>(i % 1013) / 1013.0f;
  aerial_image_view v{big.data(),
                      side,
                      side,
                      side * 16,
                      AERIAL_PIXEL_FORMAT_RGBA32F,
                      AERIAL_TRANSFER_FUNCTION_LINEAR};
  const std::string exr = f.dir + "/destroy_0.exr";
  ASSERT_EQ(aerial_image_save(exr.c_str(), &v, nullptr), AERIAL_OK) << aerial_last_error();
  const std::string pattern = f.dir + "/destroy_*.exr";
  EXPECT_GT(destroy_while_in_use<aerial_video>(
                [&] {
                  aerial_video* video = nullptr;
                  aerial_video_open(nullptr, pattern.c_str(), &video);
                  return video;
                },
                [](aerial_video* video) {
                  aerial_image* img = nullptr;
                  int32_t has = 0;
                  const aerial_status s = aerial_video_read(video, &img, &has);
                  aerial_image_destroy(img);
                  return s;
                },
                [](aerial_video* video) {
                  double fps = 0;
                  return aerial_video_fps(video, &fps);
                },
                aerial_video_destroy, "video"),
            0);
  std::remove(exr.c_str());

  // context: a long exact apply uses it; a change (set_camera) is BUSY meanwhile
  const int w = 512, h = 256;
  std::vector<float> scene(w * h * 3, 0.4f), depth(w * h), out(w * h * 3);
  for (int i = 0; i < w * h; ++i) depth[i] = 10.0f * i;
  aerial_image_view src{
      scene.data(), w, h, w * 12, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR};
  aerial_image_view dv{
      depth.data(), w, h, w * 4, AERIAL_PIXEL_FORMAT_R32F, AERIAL_TRANSFER_FUNCTION_LINEAR};
  aerial_image_view dst{
      out.data(), w, h, w * 12, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR};
  aerial_render_options ro;
  aerial_render_options_defaults(&ro);
  ro.exact = 1;
  ro.thread_count = 1;
  EXPECT_GT(destroy_while_in_use<aerial_context>(
                [] {
                  aerial_context* c = nullptr;
                  aerial_context_create(nullptr, &c);
                  return c;
                },
                [&](aerial_context* c) {
                  aerial_atmosphere a;
                  aerial_atmosphere_defaults(&a);
                  return aerial_render_apply(c, &a, &src, &dv, &dst, &ro, nullptr);
                },
                [](aerial_context* c) { return aerial_context_set_camera(c, "srgb"); },
                aerial_context_destroy, "context"),
            0);
}
