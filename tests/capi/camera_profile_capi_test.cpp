// C ABI of camera profiles (docs/camera_profile.md): load and describe, errors naming the file and
// the key, estimation and tracking through a profile, older option struct sizes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "aerial/aerial.h"

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kSize = 128;

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

const char* const kProfile = R"({"aerial_camera_profile": 1, "name": "test rig",
  "sensitivity": "srgb",
  "response": {"kind": "table", "inverse": [[0, 0.25, 1], [0, 0.5, 1], [0, 0.75, 1]]},
  "black_level": 0.0, "saturation_level": 0.99,
  "vignetting": {"center_px": [64, 64], "radius_px": 64, "coefficients": [-0.2, 0.01, 0.001]},
  "geometry": {"kind": "fisheye-equisolid", "width": 128, "height": 128, "north_rad": 0.25},
  "exposure": {"time_s": 0.002, "f_number": 5.6}})";

TEST(CameraProfileCapi, LoadDescribeAndAccessors) {
  aerial_camera_profile* p = nullptr;
  ASSERT_EQ(
      aerial_camera_profile_load(nullptr, write_file("capi_profile.json", kProfile).c_str(), &p),
      AERIAL_OK)
      << aerial_last_error();
  aerial_camera_profile_info info;
  info.struct_size = sizeof info;
  ASSERT_EQ(aerial_camera_profile_describe(p, &info), AERIAL_OK) << aerial_last_error();
  EXPECT_EQ(info.version, 1);
  EXPECT_EQ(info.has_response, 1);
  EXPECT_EQ(info.response_kind, AERIAL_RESPONSE_KIND_TABLE);
  ASSERT_EQ(info.response_table_count, 3);
  EXPECT_EQ(info.response_table_red[1], 0.25);
  EXPECT_EQ(info.response_table_green[1], 0.5);
  EXPECT_EQ(info.response_table_blue[1], 0.75);
  EXPECT_EQ(info.saturation_level, 0.99);
  EXPECT_EQ(info.has_saturation_level, 1);
  EXPECT_EQ(info.vignetting_coefficients[2], 0.001);
  EXPECT_EQ(info.has_geometry, 1);
  EXPECT_EQ(info.exposure_time_s, 0.002);
  EXPECT_TRUE(std::isnan(info.exposure_iso));
  char buf[64];
  ASSERT_EQ(aerial_camera_profile_name(p, buf, sizeof buf), AERIAL_OK);
  EXPECT_STREQ(buf, "test rig");
  ASSERT_EQ(aerial_camera_profile_sensitivity(p, buf, sizeof buf), AERIAL_OK);
  EXPECT_STREQ(buf, "srgb");
  EXPECT_EQ(aerial_camera_profile_name(p, buf, 4), AERIAL_ERROR_BUFFER_TOO_SMALL);
  aerial_projection proj;
  aerial_projection_defaults(&proj);
  ASSERT_EQ(aerial_camera_profile_projection(p, &proj), AERIAL_OK);
  EXPECT_EQ(proj.kind, AERIAL_PROJECTION_KIND_FISHEYE_EQUISOLID);
  EXPECT_EQ(proj.north_rad, 0.25);
  // a pixel: code 128 in green is u = 0.502, half-way on the table's second segment
  std::vector<unsigned char> px(kSize * kSize * 3, 128);
  const aerial_image_view v{
      px.data(), kSize, kSize, kSize * 3, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_TRANSFER_FUNCTION_SRGB};
  double rgb[3];
  int32_t clipped = -1;
  ASSERT_EQ(aerial_camera_profile_linear_rgb(p, &v, 64, 64, rgb, &clipped), AERIAL_OK)
      << aerial_last_error();
  const double u = 128 / 255.0;
  const double rho2 = 0.5 * 0.5 * 2 / (64.0 * 64.0);  // pixel centre (64.5, 64.5)
  const double gain = 1 - 0.2 * rho2 + 0.01 * rho2 * rho2 + 0.001 * rho2 * rho2 * rho2;
  EXPECT_NEAR(rgb[1], (0.5 + (u - 0.5) * 2 * 0.5) / gain, 1e-12);
  EXPECT_EQ(clipped, 0);
  px[(10 * kSize + 10) * 3] = 253;  // 253/255 ≥ 0.99
  ASSERT_EQ(aerial_camera_profile_linear_rgb(p, &v, 10, 10, rgb, &clipped), AERIAL_OK);
  EXPECT_EQ(clipped, 1);
  EXPECT_EQ(aerial_camera_profile_linear_rgb(p, &v, kSize, 0, rgb, &clipped),
            AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(aerial_last_error()).find("x = 128"), std::string::npos);
  EXPECT_EQ(aerial_camera_profile_destroy(p), AERIAL_OK);
  EXPECT_EQ(aerial_camera_profile_destroy(nullptr), AERIAL_OK);
}

TEST(CameraProfileCapi, ErrorsNameTheFileAndTheKey) {
  aerial_camera_profile* p = reinterpret_cast<aerial_camera_profile*>(1);
  const std::string bad = write_file("capi_bad_profile.json",
                                     R"({"aerial_camera_profile": 1, "geometry": {"kind":
                                        "pinhole", "width": 8, "height": 8, "fov": 1}})");
  EXPECT_EQ(aerial_camera_profile_load(nullptr, bad.c_str(), &p), AERIAL_ERROR_PARSE);
  EXPECT_EQ(p, nullptr);
  const std::string m = aerial_last_error();
  EXPECT_NE(m.find(bad + ": geometry.fov: unknown key"), std::string::npos) << m;
  EXPECT_EQ(aerial_camera_profile_load(nullptr, (bad + ".absent").c_str(), &p), AERIAL_ERROR_IO);
  EXPECT_NE(std::string(aerial_last_error()).find(".absent"), std::string::npos);
  EXPECT_EQ(aerial_camera_profile_load(nullptr, ::testing::TempDir().c_str(), &p), AERIAL_ERROR_IO);
  EXPECT_NE(std::string(aerial_last_error()).find("not a regular file"), std::string::npos);
  EXPECT_EQ(aerial_camera_profile_load(nullptr, nullptr, &p), AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(aerial_last_error()).find("path"), std::string::npos);
  EXPECT_EQ(aerial_camera_profile_from_json("{}", -1, &p), AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(aerial_last_error()).find("length = -1"), std::string::npos);
  EXPECT_EQ(aerial_camera_profile_from_json("{}", 2, &p), AERIAL_ERROR_PARSE);
  EXPECT_NE(std::string(aerial_last_error()).find("JSON text: aerial_camera_profile: missing"),
            std::string::npos)
      << aerial_last_error();
  ASSERT_EQ(aerial_camera_profile_from_json(R"({"aerial_camera_profile": 1})", 28, &p), AERIAL_OK);
  aerial_projection proj;
  aerial_projection_defaults(&proj);
  EXPECT_EQ(aerial_camera_profile_projection(p, &proj), AERIAL_ERROR_NO_DATA);
  aerial_camera_profile_info info;
  info.struct_size = sizeof info + 8;
  EXPECT_EQ(aerial_camera_profile_describe(p, &info), AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(aerial_last_error()).find("newer aerial.h"), std::string::npos);
  aerial_camera_profile_destroy(p);
  int32_t kind = -1;
  EXPECT_EQ(aerial_response_kind_from_name("table", &kind), AERIAL_OK);
  EXPECT_EQ(kind, AERIAL_RESPONSE_KIND_TABLE);
  EXPECT_STREQ(aerial_response_kind_name(AERIAL_RESPONSE_KIND_GAMMA), "gamma");
  EXPECT_EQ(aerial_response_kind_name(4), nullptr);
}

// A linear float T = 3 sky stored through a gamma-2.2 camera: the profile undoes the response,
// the geometry comes from the profile (projection NULL), and the tracker takes the profile from
// its options after the handle is destroyed.
TEST(CameraProfileCapi, EstimateAndTrackThroughTheProfile) {
  const aerial_direction sun{40 * kDeg, 135 * kDeg};
  aerial_projection proj;
  aerial_projection_defaults(&proj);
  proj.kind = AERIAL_PROJECTION_KIND_FISHEYE_EQUISOLID;
  proj.width = proj.height = kSize;
  std::vector<float> sky(kSize * kSize * 3);
  aerial_image_view v{sky.data(),
                      kSize,
                      kSize,
                      kSize * 12,
                      AERIAL_PIXEL_FORMAT_RGB32F,
                      AERIAL_TRANSFER_FUNCTION_LINEAR};
  aerial_sky_render_desc d;
  aerial_sky_render_desc_defaults(&d);
  d.turbidity = 3.0;
  d.sun = sun;
  d.projection = &proj;
  ASSERT_EQ(aerial_sky_render(&d, &v, nullptr), AERIAL_OK) << aerial_last_error();
  float peak = 0;
  for (float x : sky) peak = std::max(peak, x);
  for (float& x : sky) x = std::pow(x / (1.01f * peak), 1 / 2.2f);  // the camera's response
  const char* json = R"({"aerial_camera_profile": 1, "response": {"kind": "gamma",
      "exponent": 2.2}, "geometry": {"kind": "fisheye-equisolid", "width": 128, "height": 128}})";
  aerial_camera_profile* p = nullptr;
  ASSERT_EQ(aerial_camera_profile_from_json(json, static_cast<int64_t>(std::strlen(json)), &p),
            AERIAL_OK)
      << aerial_last_error();
  aerial_estimate_options o;
  aerial_estimate_options_defaults(&o);
  EXPECT_EQ(o.camera_profile, nullptr);
  o.sample_count = 300;
  aerial_estimate_result r;
  aerial_estimate_result_defaults(&r);
  // float frames hold p = 1 without a profile: the gamma-encoded sky is read wrong
  ASSERT_EQ(aerial_turbidity_estimate(&v, &proj, sun, &o, &r), AERIAL_OK) << aerial_last_error();
  const double t_without = r.turbidity;
  EXPECT_EQ(aerial_turbidity_estimate(&v, nullptr, sun, &o, &r), AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(aerial_last_error()).find("projection is NULL"), std::string::npos);
  o.camera_profile = p;
  ASSERT_EQ(aerial_turbidity_estimate(&v, nullptr, sun, &o, &r), AERIAL_OK) << aerial_last_error();
  EXPECT_NEAR(r.turbidity, 3.0, 0.03) << "without the profile " << t_without;
  EXPECT_GT(std::fabs(t_without - 3.0), 0.3);
  // an older struct (built before camera_profile) is accepted and reads it as NULL
  aerial_estimate_options old = o;
  old.struct_size = static_cast<uint32_t>(offsetof(aerial_estimate_options, camera_profile));
  aerial_estimate_result r_old;
  aerial_estimate_result_defaults(&r_old);
  ASSERT_EQ(aerial_turbidity_estimate(&v, &proj, sun, &old, &r_old), AERIAL_OK)
      << aerial_last_error();
  EXPECT_EQ(r_old.turbidity, t_without);

  aerial_context* ctx = nullptr;
  ASSERT_EQ(aerial_context_create(nullptr, &ctx), AERIAL_OK);
  aerial_tracker_options to;
  aerial_tracker_options_defaults(&to);
  to.camera_profile = p;
  aerial_tracker* t = nullptr;
  ASSERT_EQ(aerial_tracker_create(ctx, &to, &t), AERIAL_OK) << aerial_last_error();
  aerial_camera_profile_destroy(p);  // the tracker holds its own copy
  aerial_tracker_result tr;
  aerial_tracker_result_defaults(&tr);
  o.camera_profile = nullptr;
  ASSERT_EQ(aerial_tracker_update(t, &v, nullptr, sun, 0.0, &o, &tr, nullptr), AERIAL_OK)
      << aerial_last_error();
  EXPECT_NEAR(tr.turbidity, 3.0, 0.03);
  aerial_tracker_destroy(t);
  aerial_context_destroy(ctx);
}

}  // namespace
