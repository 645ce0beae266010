// C ABI of projections, sun, estimation and sky synthesis: results through the public header only,
// and every bad input answered with a status and a message naming the argument.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "aerial/aerial.h"
#include "tests/capi/owned_image.hpp"

namespace {

constexpr double kDeg = M_PI / 180.0;

struct Image {
  std::vector<unsigned char> bytes;
  aerial_image_view view{};
  Image(int w, int h, int32_t format, int32_t transfer) {
    const int bpp = aerial_pixel_format_bytes(format);
    bytes.assign(static_cast<std::size_t>(w) * h * bpp, 0);
    view.data = bytes.data();
    view.width = w;
    view.height = h;
    view.stride_bytes = static_cast<int64_t>(w) * bpp;
    view.format = format;
    view.transfer = transfer;
  }
};

aerial_projection fisheye(int w, int h) {
  aerial_projection p;
  aerial_projection_defaults(&p);
  p.width = w;
  p.height = h;
  return p;
}

aerial_direction sun_dir() { return {40 * kDeg, 135 * kDeg}; }

Image render_sky(double T, int size, int32_t format, int32_t transfer, double exposure = 0.05) {
  Image img(size, size, format, transfer);
  aerial_projection p = fisheye(size, size);
  aerial_sky_render_desc d;
  aerial_sky_render_desc_defaults(&d);
  d.turbidity = T;
  d.sun = sun_dir();
  d.projection = &p;
  d.exposure = exposure;
  double lmax = 0;
  EXPECT_EQ(aerial_sky_render(&d, &img.view, &lmax), AERIAL_OK) << aerial_last_error();
  EXPECT_GT(lmax, 0);
  return img;
}

void expect_error(aerial_status s, aerial_status expected, const char* word) {
  EXPECT_EQ(s, expected) << aerial_status_name(s) << ": " << aerial_last_error();
  EXPECT_NE(std::string(aerial_last_error()).find(word), std::string::npos)
      << "message '" << aerial_last_error() << "' should name '" << word << "'";
}

TEST(EstimateCapi, EstimatesTheRenderedTurbidity) {
  Image img = render_sky(4.0, 512, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR);
  aerial_projection p = fisheye(512, 512);
  aerial_estimate_options o;
  aerial_estimate_options_defaults(&o);
  aerial_estimate_result r;
  aerial_estimate_result_defaults(&r);
  ASSERT_EQ(aerial_turbidity_estimate(&img.view, &p, sun_dir(), &o, &r), AERIAL_OK)
      << aerial_last_error();
  EXPECT_NEAR(r.turbidity, 4.0, 1e-3);  // float frame: only float32 rounding remains
  EXPECT_EQ(r.termination, AERIAL_TERMINATION_CONVERGED);
  EXPECT_EQ(r.samples_used, 100);
  EXPECT_EQ(r.inliers, 100);
  EXPECT_TRUE(r.flags & AERIAL_ESTIMATE_RANSAC_SKIPPED);
  EXPECT_TRUE(r.flags & AERIAL_ESTIMATE_AIRLIGHT_SET);
  EXPECT_GT(r.airlight_rgb[2], 0);
  EXPECT_GE(r.turbidity_sigma, 0);
  EXPECT_LE(r.final_cost, r.initial_cost);
  // The same seed gives the same result.
  aerial_estimate_result r2;
  aerial_estimate_result_defaults(&r2);
  ASSERT_EQ(aerial_turbidity_estimate(&img.view, &p, sun_dir(), &o, &r2), AERIAL_OK);
  EXPECT_EQ(r.turbidity, r2.turbidity);
}

TEST(EstimateCapi, ExplicitSamples) {
  std::vector<aerial_direction> d;
  std::vector<double> y;
  for (int i = 0; i < 60; ++i) {
    aerial_direction v{(5 + (i * 37) % 80) * kDeg, (i * 53 % 360) * kDeg};
    double ratio = 0;
    aerial_direction ref{0, 0};
    ASSERT_EQ(aerial_sky_luminance_ratio(6.0, sun_dir(), v, ref, &ratio), AERIAL_OK)
        << aerial_last_error();
    if (std::acos(std::cos(v.zenith_rad) * std::cos(40 * kDeg) +
                  std::sin(v.zenith_rad) * std::sin(40 * kDeg) *
                      std::cos(v.azimuth_rad - 135 * kDeg)) < 5 * kDeg)
      continue;
    d.push_back(v);
    y.push_back(1234.5 * ratio);  // any scale
  }
  aerial_estimate_result r;
  aerial_estimate_result_defaults(&r);
  ASSERT_EQ(aerial_turbidity_estimate_samples(d.data(), y.data(), static_cast<int32_t>(d.size()),
                                              sun_dir(), nullptr, &r),
            AERIAL_OK)
      << aerial_last_error();
  EXPECT_NEAR(r.turbidity, 6.0, 1e-6);
  expect_error(aerial_turbidity_estimate_samples(d.data(), y.data(), 0, sun_dir(), nullptr, &r),
               AERIAL_ERROR_NO_DATA, "count");
  y[3] = NAN;
  expect_error(aerial_turbidity_estimate_samples(d.data(), y.data(), static_cast<int32_t>(d.size()),
                                                 sun_dir(), nullptr, &r),
               AERIAL_ERROR_INVALID_ARGUMENT, "luminance[3]");
}

TEST(EstimateCapi, BadInputGetsAStatusAndAMessage) {
  aerial_projection p = fisheye(256, 256);
  aerial_estimate_options o;
  aerial_estimate_options_defaults(&o);
  aerial_estimate_result r;
  aerial_estimate_result_defaults(&r);

  Image black(256, 256, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_TRANSFER_FUNCTION_SRGB);
  expect_error(aerial_turbidity_estimate(&black.view, &p, sun_dir(), &o, &r), AERIAL_ERROR_NO_DATA,
               "dark");
  Image white(256, 256, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_TRANSFER_FUNCTION_SRGB);
  std::fill(white.bytes.begin(), white.bytes.end(), 255);
  expect_error(aerial_turbidity_estimate(&white.view, &p, sun_dir(), &o, &r), AERIAL_ERROR_NO_DATA,
               "saturated");

  Image sky = render_sky(3.0, 256, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_TRANSFER_FUNCTION_SRGB);
  Image mask(256, 256, AERIAL_PIXEL_FORMAT_R8, AERIAL_TRANSFER_FUNCTION_LINEAR);  // all zero: empty
  o.sky_mask = &mask.view;
  expect_error(aerial_turbidity_estimate(&sky.view, &p, sun_dir(), &o, &r), AERIAL_ERROR_NO_DATA,
               "masked");
  o.sky_mask = nullptr;

  expect_error(aerial_turbidity_estimate(&sky.view, &p, {100 * kDeg, 0}, &o, &r),
               AERIAL_ERROR_OUT_OF_DOMAIN, "sun");
  o.sample_count = 0;
  expect_error(aerial_turbidity_estimate(&sky.view, &p, sun_dir(), &o, &r),
               AERIAL_ERROR_INVALID_ARGUMENT, "sample_count");
  aerial_estimate_options_defaults(&o);

  Image one(1, 1, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_TRANSFER_FUNCTION_SRGB);
  one.bytes = {100, 120, 200};
  one.view.data = one.bytes.data();
  aerial_projection p1 = fisheye(1, 1);
  const aerial_status s1 = aerial_turbidity_estimate(&one.view, &p1, sun_dir(), &o, &r);
  EXPECT_EQ(s1, AERIAL_ERROR_NO_DATA) << aerial_last_error();
  EXPECT_NE(std::string(aerial_last_error()).find("samples"), std::string::npos);

  Image nan(64, 64, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR);
  float* f = reinterpret_cast<float*>(nan.bytes.data());
  for (int i = 0; i < 64 * 64 * 3; ++i) f[i] = NAN;
  aerial_projection p64 = fisheye(64, 64);
  expect_error(aerial_turbidity_estimate(&nan.view, &p64, sun_dir(), &o, &r), AERIAL_ERROR_NO_DATA,
               "not finite");

  expect_error(aerial_turbidity_estimate(nullptr, &p, sun_dir(), &o, &r),
               AERIAL_ERROR_INVALID_ARGUMENT, "sky");
  aerial_projection wrong = fisheye(300, 256);
  expect_error(aerial_turbidity_estimate(&sky.view, &wrong, sun_dir(), &o, &r),
               AERIAL_ERROR_INVALID_ARGUMENT, "projection");
  o.robust_mode = 7;
  expect_error(aerial_turbidity_estimate(&sky.view, &p, sun_dir(), &o, &r),
               AERIAL_ERROR_INVALID_ARGUMENT, "robust_mode");
}

TEST(EstimateCapi, FilesAndCalibration) {
  TestImage img_owner;
  aerial_image_view& img = img_owner.view;
  expect_error(img_owner.load("/nonexistent/sky.png"), AERIAL_ERROR_IO, "sky.png");
  const std::string dir = ::testing::TempDir();
  const std::string noK = dir + "/noK.yaml", noD = dir + "/noD.json", ok = dir + "/ok.yaml";
  std::ofstream(noK) << "%YAML:1.0\n---\nD: !!opencv-matrix\n   rows: 4\n   cols: 1\n   dt: d\n"
                        "   data: [ 0.1, 0.01, 0.0, 0.0 ]\n";
  std::ofstream(noD) << R"({"K": [[300, 0, 320], [0, 300, 240], [0, 0, 1]]})";
  std::ofstream(ok) << "%YAML:1.0\n---\nK: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                       "   data: [ 300., 0., 320., 0., 301., 240., 0., 0., 1. ]\n"
                       "D: !!opencv-matrix\n   rows: 4\n   cols: 1\n   dt: d\n"
                       "   data: [ 0.1, 0.01, 0.0, 0.0 ]\n";
  aerial_projection p = fisheye(640, 480);
  expect_error(aerial_projection_load_calibration(&p, noK.c_str()), AERIAL_ERROR_PARSE, "K");
  expect_error(aerial_projection_load_calibration(&p, noD.c_str()), AERIAL_ERROR_PARSE,
               "distortion");
  expect_error(aerial_projection_load_calibration(&p, "/nonexistent/calib.yaml"), AERIAL_ERROR_IO,
               "calib.yaml");
  ASSERT_EQ(aerial_projection_load_calibration(&p, ok.c_str()), AERIAL_OK) << aerial_last_error();
  EXPECT_EQ(p.kind, AERIAL_PROJECTION_KIND_KANNALA_BRANDT);
  EXPECT_DOUBLE_EQ(p.camera_matrix[4], 301.0);
  aerial_direction d;
  int32_t valid = 0;
  ASSERT_EQ(aerial_projection_pixel_to_direction(&p, 320.5, 240.5, &d, &valid), AERIAL_OK);
  EXPECT_EQ(valid, 1);
  EXPECT_NEAR(d.zenith_rad, 0, 1e-9);
}

TEST(EstimateCapi, ProjectionNamesAndConventions) {
  int32_t kind = -1;
  ASSERT_EQ(aerial_projection_kind_from_name("equirectangular", &kind), AERIAL_OK);
  EXPECT_EQ(kind, AERIAL_PROJECTION_KIND_EQUIRECTANGULAR);
  EXPECT_STREQ(aerial_projection_kind_name(AERIAL_PROJECTION_KIND_FISHEYE_EQUISOLID),
               "fisheye-equisolid");
  expect_error(aerial_projection_kind_from_name("stereographic", &kind), AERIAL_ERROR_NOT_FOUND,
               "stereographic");
  ASSERT_EQ(aerial_projection_kind_from_name("pinhole", &kind), AERIAL_OK);
  EXPECT_EQ(kind, AERIAL_PROJECTION_KIND_PINHOLE);
  EXPECT_STREQ(aerial_projection_kind_name(AERIAL_PROJECTION_KIND_FISHEYE_POLYNOMIAL),
               "fisheye-polynomial");
  aerial_projection p = fisheye(100, 100);
  aerial_direction d;
  int32_t valid = 0;
  ASSERT_EQ(aerial_projection_pixel_to_direction(&p, 10, 50, &d, &valid), AERIAL_OK);
  ASSERT_EQ(valid, 1);
  EXPECT_NEAR(d.azimuth_rad, M_PI / 2, 1e-9);  // east at the left
  double x, y;
  ASSERT_EQ(aerial_projection_direction_to_pixel(&p, {M_PI / 4, 0}, &x, &y, &valid), AERIAL_OK);
  EXPECT_EQ(valid, 1);
  EXPECT_NEAR(x, 50, 1e-9);
  EXPECT_NEAR(y, 25, 1e-9);  // north up
}

TEST(SunCapi, PositionParseAndDetect) {
  double t = 0;
  ASSERT_EQ(aerial_utc_parse("2003-10-17T19:30:30Z", &t), AERIAL_OK);
  expect_error(aerial_utc_parse("2003-10-17 19:30", &t), AERIAL_ERROR_PARSE, "2003-10-17 19:30");
  aerial_sun_query q;
  aerial_sun_query_defaults(&q);
  q.unix_time_s = t;
  q.latitude_deg = 39.742476;
  q.longitude_deg = -105.1786;
  q.elevation_m = 1830.14;
  q.pressure_mbar = 820;
  q.temperature_c = 11;
  q.delta_t_s = 67;
  aerial_sun_position s;
  s.struct_size = sizeof s;
  ASSERT_EQ(aerial_sun_position_compute(&q, &s), AERIAL_OK) << aerial_last_error();
  EXPECT_NEAR(s.apparent_zenith_rad / kDeg, 50.111622, 1e-5);
  EXPECT_NEAR(s.azimuth_rad / kDeg, 194.340241, 1e-5);
  q.latitude_deg = 95;
  expect_error(aerial_sun_position_compute(&q, &s), AERIAL_ERROR_OUT_OF_DOMAIN, "latitude_deg");

  // Detection on an 8-bit sky with a clipped sun disk of 1° radius painted in.
  // Exposed for the sky (zenith ≈ 0.1 linear), as a sky camera would be; only the disk clips.
  Image img = render_sky(2.5, 512, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_TRANSFER_FUNCTION_SRGB, 0.02);
  aerial_projection p = fisheye(512, 512);
  for (int y = 0; y < 512; ++y)
    for (int x = 0; x < 512; ++x) {
      aerial_direction v;
      int32_t ok = 0;
      aerial_projection_pixel_to_direction(&p, x + 0.5, y + 0.5, &v, &ok);
      const double c =
          std::cos(v.zenith_rad) * std::cos(40 * kDeg) +
          std::sin(v.zenith_rad) * std::sin(40 * kDeg) * std::cos(v.azimuth_rad - 135 * kDeg);
      if (ok && c > std::cos(1 * kDeg))
        for (int k = 0; k < 3; ++k) img.bytes[(y * 512 + x) * 3 + k] = 255;
    }
  aerial_direction found;
  double confidence = 0;
  ASSERT_EQ(aerial_sun_detect(&img.view, &p, &found, &confidence), AERIAL_OK)
      << aerial_last_error();
  const double cosang =
      std::cos(found.zenith_rad) * std::cos(40 * kDeg) +
      std::sin(found.zenith_rad) * std::sin(40 * kDeg) * std::cos(found.azimuth_rad - 135 * kDeg);
  EXPECT_LT(std::acos(std::fmin(1.0, cosang)) / kDeg, 3.0);
  EXPECT_GT(confidence, 0.3);
}

TEST(SkyCapi, RenderRejectsBadDesc) {
  Image img(64, 64, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_TRANSFER_FUNCTION_SRGB);
  aerial_sky_render_desc d;
  aerial_sky_render_desc_defaults(&d);
  d.turbidity = 0.5;
  expect_error(aerial_sky_render(&d, &img.view, nullptr), AERIAL_ERROR_OUT_OF_DOMAIN, "turbidity");
  aerial_sky_render_desc_defaults(&d);
  d.sun.zenith_rad = 2.0;
  expect_error(aerial_sky_render(&d, &img.view, nullptr), AERIAL_ERROR_OUT_OF_DOMAIN, "sun");
  aerial_sky_render_desc_defaults(&d);
  Image depth(64, 64, AERIAL_PIXEL_FORMAT_R32F, AERIAL_TRANSFER_FUNCTION_LINEAR);
  expect_error(aerial_sky_render(&d, &depth.view, nullptr), AERIAL_ERROR_INVALID_ARGUMENT,
               "format");
  double airlight[3];
  aerial_projection p = fisheye(64, 64);
  Image sky = render_sky(3.0, 64, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR);
  ASSERT_EQ(aerial_airlight_estimate(&sky.view, &p, 10 * kDeg, 95, airlight), AERIAL_OK)
      << aerial_last_error();
  EXPECT_GT(airlight[0], 0);
  expect_error(aerial_airlight_estimate(&sky.view, &p, 10 * kDeg, 0, airlight),
               AERIAL_ERROR_INVALID_ARGUMENT, "percentile");
}

// A float view tagged sRGB would get linear values under an sRGB tag: refused (UNSUPPORTED naming
// image.transfer), nothing written. Hosek–Wilkie's domain is elevation [0, π/2]: a sun on the
// horizon (zenith π/2) renders; beyond it is OUT_OF_DOMAIN; Preetham needs zenith < π/2.
TEST(SkyCapi, FloatSrgbRefusedAndHosekSunOnTheHorizonRendered) {
  const int n = 32;
  aerial_sky_render_desc d;
  aerial_sky_render_desc_defaults(&d);
  for (int32_t f : {AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_PIXEL_FORMAT_RGBA32F}) {
    Image img(n, n, f, AERIAL_TRANSFER_FUNCTION_SRGB);
    std::fill(img.bytes.begin(), img.bytes.end(), 0x5A);
    expect_error(aerial_sky_render(&d, &img.view, nullptr), AERIAL_ERROR_UNSUPPORTED,
                 "image.transfer = srgb");
    EXPECT_TRUE(
        std::all_of(img.bytes.begin(), img.bytes.end(), [](unsigned char b) { return b == 0x5A; }));
  }
  d.sky_model = AERIAL_SKY_MODEL_HOSEK_WILKIE;
  d.turbidity = 3.0;
  for (double zenith : {M_PI / 2, 0.0}) {
    d.sun.zenith_rad = zenith;
    Image img(n, n, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR);
    double lmax = -1;
    ASSERT_EQ(aerial_sky_render(&d, &img.view, &lmax), AERIAL_OK)
        << "sun zenith " << zenith << ": " << aerial_last_error();
    EXPECT_GT(lmax, 0.0);
    const float* px = reinterpret_cast<const float*>(img.bytes.data());
    float peak = 0;
    for (int i = 0; i < n * n * 3; ++i) {
      ASSERT_TRUE(std::isfinite(px[i]) && px[i] >= 0) << i;
      peak = std::max(peak, px[i]);
    }
    EXPECT_GT(peak, 0.0f);
  }
  Image img(n, n, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR);
  d.sun.zenith_rad = std::nextafter(M_PI / 2, 4.0);
  expect_error(aerial_sky_render(&d, &img.view, nullptr), AERIAL_ERROR_OUT_OF_DOMAIN,
               "sun elevation");
  d.sky_model = AERIAL_SKY_MODEL_PREETHAM;
  d.sun.zenith_rad = M_PI / 2;
  expect_error(aerial_sky_render(&d, &img.view, nullptr), AERIAL_ERROR_OUT_OF_DOMAIN,
               "sun.zenith_rad");
}

}  // namespace
