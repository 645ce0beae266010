// Camera profiles (docs/camera_profile.md): the JSON reader's bounds and messages, the profile's
// linearisation (black level, inverse response, vignetting), and estimation through it.
#include "core/camera/camera_profile.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "core/common/json.hpp"
#include "core/common/srgb.hpp"
#include "core/estimate/frame_estimate.hpp"
#include "core/sky/preetham.hpp"
#include "core/sky/sky_render.hpp"

namespace aerial {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The message of the Parse (or other) error text throws, "" when it parses.
std::string parse_error(const std::string& text, ErrorKind* kind = nullptr) {
  try {
    parse_camera_profile(text, "test.json");
  } catch (const Error& e) {
    if (kind) *kind = e.kind();
    return e.what();
  }
  return "";
}

TEST(CameraProfile, FullFileReadsEveryField) {
  const CameraProfile p = parse_camera_profile(R"({
    "aerial_camera_profile": 1, "name": "rig \u00e9", "sensitivity": "srgb",
    "response": {"kind": "gamma", "exponent": 2.2},
    "black_level": 0.02, "saturation_level": 0.95,
    "vignetting": {"center_px": [100, 90], "radius_px": 80, "coefficients": [-0.3, 0.05]},
    "geometry": {"kind": "fisheye-polynomial", "width": 200, "height": 180,
                 "principal_point_px": [101, 91], "radius_px": 85,
                 "radial_polynomial": [0.7230, 0.0252, -0.0499, -0.0004325], "north_rad": 0.5,
                 "mirrored": true, "rotation_quaternion": [1, 0, 0, 0]},
    "exposure": {"time_s": 0.001, "iso": 100, "f_number": 8}})",
                                               "test.json");
  EXPECT_EQ(p.name, "rig \xc3\xa9");
  EXPECT_EQ(p.sensitivity, "srgb");
  EXPECT_TRUE(p.has_response);
  EXPECT_EQ(p.response_kind, ResponseKind::Gamma);
  EXPECT_EQ(p.response_exponent, 2.2);
  EXPECT_EQ(p.black_level, 0.02);
  EXPECT_TRUE(p.has_saturation_level);
  EXPECT_EQ(p.saturation_level, 0.95);
  EXPECT_TRUE(p.has_vignetting);
  EXPECT_EQ(p.vignetting_coefficients[0], -0.3);
  EXPECT_EQ(p.vignetting_coefficients[1], 0.05);
  EXPECT_EQ(p.vignetting_coefficients[2], 0.0);
  ASSERT_TRUE(p.has_geometry);
  EXPECT_EQ(p.geometry.kind, ProjectionKind::FisheyePolynomial);
  EXPECT_EQ(p.geometry.center_offset_px[0], 1.0);  // principal point − image centre
  EXPECT_EQ(p.geometry.center_offset_px[1], 1.0);
  EXPECT_EQ(p.geometry.radial_polynomial[3], -0.0004325);
  EXPECT_EQ(p.geometry.radial_polynomial[4], 0.0);
  EXPECT_TRUE(p.geometry.mirrored);
  EXPECT_TRUE(p.has_exposure);
  EXPECT_EQ(p.exposure_iso, 100);
}

TEST(CameraProfile, OnlyTheVersionIsRequired) {
  const CameraProfile p = parse_camera_profile(R"({"aerial_camera_profile": 1})", "t");
  EXPECT_FALSE(p.has_response || p.has_vignetting || p.has_geometry || p.has_exposure ||
               p.has_saturation_level);
  for (int k = 0; k < 256; ++k) EXPECT_EQ(p.code_to_linear[1][k], k / 255.0);
}

TEST(CameraProfile, ErrorsNameTheKeyAndTheFile) {
  struct Case {
    const char* text;
    const char* expect;  // a piece of the message
  };
  const Case cases[] = {
      {R"({"name": "x"})", "test.json: aerial_camera_profile: missing"},
      {R"({"aerial_camera_profile": 2})", "written for a newer aerial"},
      {R"({"aerial_camera_profile": 1.5})", "positive integer version"},
      {R"({"aerial_camera_profile": 1, "vigneting": {}})", "vigneting: unknown key"},
      {R"({"aerial_camera_profile": 1, "response": {"kind": "gamma", "exponent": 2, "gain": 1}})",
       "response.gain: unknown key"},
      {R"({"aerial_camera_profile": 1, "response": {"kind": "log"}})", "response.kind: \"log\""},
      {R"({"aerial_camera_profile": 1, "response": {"kind": "table", "inverse": [[0, 1], [0, 1]]}})",
       "response.inverse: 2 channels"},
      {R"({"aerial_camera_profile": 1, "response": {"kind": "table",
           "inverse": [[0, 0.5, 1], [0, 0.6, 0.4, 1], [0, 0.5, 1]]}})",
       "response.inverse[1]: 4 samples"},
      {R"({"aerial_camera_profile": 1, "response": {"kind": "table",
           "inverse": [[0, 0.5, 1], [0, 0.6, 0.4], [0, 0.5, 1]]}})",
       "response.inverse[1][2]: = 0.4"},
      {R"({"aerial_camera_profile": 1, "response": {"kind": "table",
           "inverse": [[0, 0.5, 0.9], [0, 0.5, 1], [0, 0.5, 1]]}})",
       "response.inverse[0][2]: = 0.9"},
      {R"({"aerial_camera_profile": 1, "response": {"kind": "table",
           "inverse": [[0, "a", 1], [0, 0.5, 1], [0, 0.5, 1]]}})",
       "response.inverse[0][1]: expected a number, found a string"},
      {R"({"aerial_camera_profile": 1, "black_level": 1})", "black_level: = 1"},
      {R"({"aerial_camera_profile": 1, "black_level": 0.5, "saturation_level": 0.4})",
       "saturation_level: = 0.4"},
      {R"({"aerial_camera_profile": 1, "vignetting": {"center_px": [1, 2], "radius_px": 3}})",
       "vignetting.coefficients: missing"},
      {R"({"aerial_camera_profile": 1, "vignetting": {"center_px": [1, 2], "radius_px": 3,
           "coefficients": [-1.5]}})",
       "vignetting.coefficients: the gain"},
      {R"({"aerial_camera_profile": 1, "geometry": {"kind": "fisheye", "width": 4, "height": 4}})",
       "geometry.kind: \"fisheye\""},
      {R"({"aerial_camera_profile": 1, "geometry": {"kind": "pinhole", "width": 4}})",
       "geometry.height: missing"},
      {R"({"aerial_camera_profile": 1, "geometry": {"kind": "fisheye-polynomial", "width": 4,
           "height": 4, "radial_polynomial": [-1]}})",
       "geometry: projection.radial_polynomial[0]"},
      {R"({"aerial_camera_profile": 1, "geometry": {"kind": "pinhole", "width": 4, "height": 4,
           "rotation": [1, 0, 0, 0, 1, 0, 0, 0, 1], "rotation_quaternion": [1, 0, 0, 0]}})",
       "not both"},
      {R"({"aerial_camera_profile": 1, "exposure": {"time_s": -1}})", "exposure.time_s: = -1"},
      {R"({"aerial_camera_profile": 1, "name": "a", "name": "b"})", "key \"name\" given twice"},
      {R"({"aerial_camera_profile": 1} x)", "text after the JSON value"},
      {"{\"aerial_camera_profile\": 1,\n \"name\": tru}", "test.json:2: unexpected character"},
      {R"([1])", "(top level): expected an object"},
  };
  for (const Case& c : cases) {
    ErrorKind kind = ErrorKind::Io;
    const std::string m = parse_error(c.text, &kind);
    EXPECT_NE(m.find(c.expect), std::string::npos) << "text: " << c.text << "\nmessage: " << m;
    EXPECT_EQ(kind, ErrorKind::Parse) << m;
    EXPECT_EQ(m.rfind("test.json", 0), 0u) << m;
  }
}

TEST(CameraProfile, NestingAndSizeAreBoundedBeforeParsing) {
  std::string deep = "{\"aerial_camera_profile\": 1, \"name\": ";
  for (int i = 0; i < kJsonMaxDepth + 1; ++i) deep += "[";
  EXPECT_NE(parse_error(deep).find("nested deeper than 16 levels"), std::string::npos);
  // within the depth limit, the unknown key is what is refused
  EXPECT_NE(parse_error(R"({"aerial_camera_profile": 1, "x": [[[[1]]]]})").find("x: unknown key"),
            std::string::npos);
  const std::string big(kJsonMaxBytes + 1, ' ');
  EXPECT_NE(parse_error(big).find("more than the limit"), std::string::npos);

  const std::string dir = ::testing::TempDir() + "camera_profile_dir";
  ::mkdir(dir.c_str(), 0700);
  try {
    load_camera_profile(dir);
    ADD_FAILURE() << "a directory was read as a profile";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Io);
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  try {
    load_camera_profile(dir + "/absent.json");
    ADD_FAILURE() << "an absent file was read";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Io);
    EXPECT_NE(std::string(e.what()).find("absent.json"), std::string::npos) << e.what();
  }
  const std::string path = ::testing::TempDir() + "camera_profile_ok.json";
  std::ofstream(path) << R"({"aerial_camera_profile": 1, "response": {"kind": "srgb"}})";
  EXPECT_EQ(load_camera_profile(path).response_kind, ResponseKind::Srgb);
  std::ofstream(path) << R"({"aerial_camera_profile": 1, "respons": {"kind": "srgb"}})";
  try {
    load_camera_profile(path);
    ADD_FAILURE() << "a misspelt key was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": respons: unknown key"), std::string::npos)
        << e.what();
  }
}

TEST(CameraProfile, LinearisationIsTheDocumentedFormula) {
  // table: 5 samples, channel 1 a straight line, channels 0 and 2 curved
  const CameraProfile t = parse_camera_profile(R"({"aerial_camera_profile": 1,
      "response": {"kind": "table", "inverse": [[0, 0.05, 0.2, 0.5, 1], [0, 0.25, 0.5, 0.75, 1],
                                                [0, 0.1, 0.3, 0.6, 1]]},
      "black_level": 0.1})",
                                               "t");
  // v = 0.55: u = (0.55 − 0.1)/0.9 = 0.5, i.e. entry 2 exactly
  EXPECT_NEAR(profile_linear(t, 0, 0.55), 0.2, 1e-15);
  EXPECT_NEAR(profile_linear(t, 2, 0.55), 0.3, 1e-15);
  // u = 0.625: halfway between entries 2 and 3
  EXPECT_NEAR(profile_linear(t, 0, 0.1 + 0.9 * 0.625), 0.35, 1e-15);
  EXPECT_EQ(profile_linear(t, 1, 0.05), 0.0);  // below the black level
  EXPECT_NEAR(profile_linear(t, 1, 1.0), 1.0, 1e-15);
  for (int k = 0; k < 256; ++k) EXPECT_EQ(t.code_to_linear[0][k], profile_linear(t, 0, k / 255.0));

  const CameraProfile g =
      parse_camera_profile(R"({"aerial_camera_profile": 1, "response": {"kind": "gamma",
                              "exponent": 2.2}})",
                           "g");
  EXPECT_NEAR(profile_linear(g, 1, 0.5), std::pow(0.5, 2.2), 1e-15);
  const CameraProfile s =
      parse_camera_profile(R"({"aerial_camera_profile": 1, "response": {"kind": "srgb"}})", "s");
  for (int k = 0; k < 256; ++k) EXPECT_NEAR(s.code_to_linear[2][k], srgb_decode_table()[k], 1e-7);

  // vignetting divides: observed = true · (1 + a2 ρ²) with ρ = r / radius
  const CameraProfile v = parse_camera_profile(R"({"aerial_camera_profile": 1,
      "vignetting": {"center_px": [10, 10], "radius_px": 10, "coefficients": [-0.35]}})",
                                               "v");
  std::vector<unsigned char> px(20 * 20 * 3, 100);
  const ImageView f{px.data(), 20, 20, 60, PixelFormat::RGB8, Transfer::Linear};
  std::array<double, 3> rgb;
  ASSERT_TRUE(profile_linear_rgb(v, f, 19, 9, &rgb, nullptr));  // centre (19.5, 9.5): ρ² = 0.905
  const double rho2 = (9.5 * 9.5 + 0.5 * 0.5) / 100.0;
  EXPECT_NEAR(rgb[1], (100 / 255.0) / (1 - 0.35 * rho2), 1e-15);
}

// A T = 4 Preetham sky seen by a fisheye whose image falls off radially by 35 % at the rim
// (gain 1 − 0.35 ρ², ρ = r / image-circle radius), stored as 8-bit sRGB. Without a profile the
// fall-off is read as sky structure and T moves; with the profile's vignetting it is divided out
// and T is back within 1 % of 4 (the tolerance: the same frame without vignetting, 8-bit and 400
// samples, gives T within 0.1 %; 1 % is the accuracy a camera profile is asked to restore).
TEST(CameraProfile, VignettingDividedOutGivesTBack) {
  constexpr int kSize = 512;
  constexpr double kT = 4.0;
  const Direction sun{40 * kDeg, 135 * kDeg};
  Projection proj;
  proj.width = proj.height = kSize;
  std::vector<float> linear(kSize * kSize * 3);
  const ImageView f32{linear.data(),       kSize,           kSize, kSize * 12,
                      PixelFormat::RGB32F, Transfer::Linear};
  SkyRenderParams rp;
  rp.turbidity = kT;
  rp.sun = sun;
  rp.exposure = 0.3 / (zenith_luminance_cd_per_m2(kT, sun.zenith_rad) / 1000.0);
  render_sky(rp, proj, f32);
  const double r_px = kSize / 2.0, a2 = -0.35;
  std::vector<unsigned char> plain(linear.size()), vignetted(linear.size());
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const double dx = x + 0.5 - kSize / 2.0, dy = y + 0.5 - kSize / 2.0;
      const double gain = 1 + a2 * (dx * dx + dy * dy) / (r_px * r_px);
      for (int c = 0; c < 3; ++c) {
        const std::size_t i = (static_cast<std::size_t>(y) * kSize + x) * 3 + c;
        plain[i] = srgb_encode_u8(std::min(1.0f, linear[i]));
        vignetted[i] = srgb_encode_u8(std::min(1.0f, static_cast<float>(linear[i] * gain)));
      }
    }
  const ImageView u8_plain{plain.data(),      kSize,         kSize, kSize * 3,
                           PixelFormat::RGB8, Transfer::Srgb};
  const ImageView u8_vignetted{vignetted.data(),  kSize,         kSize, kSize * 3,
                               PixelFormat::RGB8, Transfer::Srgb};
  const CameraProfile profile = parse_camera_profile(
      R"({"aerial_camera_profile": 1, "response": {"kind": "srgb"},
          "vignetting": {"center_px": [256, 256], "radius_px": 256, "coefficients": [-0.35]}})",
      "vignetting.json");
  const Projector projector(proj);
  SkySamplerOptions so;
  so.sample_count = 400;
  TurbidityEstimateOptions eo;
  const double t_plain =
      estimate_turbidity_frame(u8_plain, projector, sun, so, eo).estimate.attenuation_turbidity;
  const double t_without =
      estimate_turbidity_frame(u8_vignetted, projector, sun, so, eo).estimate.attenuation_turbidity;
  so.profile = &profile;
  const FrameEstimate with = estimate_turbidity_frame(u8_vignetted, projector, sun, so, eo);
  std::printf(
      "T = %.3f unvignetted, %.3f with 35 %% fall-off and no profile, %.3f through the "
      "profile (response exponent %.3f, held)\n",
      t_plain, t_without, with.estimate.attenuation_turbidity, with.estimate.response_exponent);
  EXPECT_NEAR(t_plain, kT, 0.01 * kT);
  EXPECT_GT(std::fabs(t_without - kT), 0.01 * kT);  // the fall-off matters without the profile
  EXPECT_NEAR(with.estimate.attenuation_turbidity, kT, 0.01 * kT);
  EXPECT_EQ(with.estimate.response_exponent, 1.0);  // the profile's response: p held at 1
  EXPECT_EQ(with.estimate.flags & kEstimateResponseFitted, 0u);
  // The horizon airlight through the profile: the same band pixels (a fixed seed) with the
  // fall-off divided out, so the unvignetted frame's airlight within the 8-bit quantisation there
  // (one sRGB code at the horizon's 0.4–0.8 is ≤ 0.6 %, divided by the rim's gain 0.65: ≤ 1 %);
  // without the profile it is the rim's, 35 % low.
  std::array<double, 3> a_plain, a_vignetted, a_with;
  ASSERT_TRUE(measure_frame_airlight(u8_plain, projector, nullptr, &a_plain));
  ASSERT_TRUE(measure_frame_airlight(u8_vignetted, projector, nullptr, &a_vignetted));
  ASSERT_TRUE(with.airlight_set);
  a_with = with.airlight_rgb;
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(a_with[c], a_plain[c], 0.01 * a_plain[c]) << "channel " << c;
    EXPECT_LT(a_vignetted[c], 0.8 * a_plain[c]) << "channel " << c;
  }
}

// A profile's saturation level rejects the channels it clips; a float frame is clipped too.
TEST(CameraProfile, SaturationLevelIsTheCamerasOwn) {
  const CameraProfile p =
      parse_camera_profile(R"({"aerial_camera_profile": 1, "saturation_level": 0.5})", "s");
  std::vector<float> px = {0.2f, 0.4f, 0.6f};
  const ImageView f{px.data(), 1, 1, 12, PixelFormat::RGB32F, Transfer::Linear};
  std::array<double, 3> rgb;
  EXPECT_FALSE(profile_linear_rgb(p, f, 0, 0, &rgb, nullptr));
  px[2] = 0.45f;
  EXPECT_TRUE(profile_linear_rgb(p, f, 0, 0, &rgb, nullptr));
  EXPECT_NEAR(rgb[2], 0.45, 1e-7);
}

}  // namespace
}  // namespace aerial
