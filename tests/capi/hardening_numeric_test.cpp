// Issue 10 through the C ABI: no NaN/Inf with status OK (row 6), skies without structure never
// "converged" (row 8), a tracker that cannot be poisoned (row 9), saturation_level that cannot
// overflow (row 10).
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "aerial/aerial.h"

namespace {
constexpr double kDeg = M_PI / 180.0;
const aerial_direction kSun{40 * kDeg, 135 * kDeg};

bool message_has(const char* what) {
  return std::string(aerial_last_error()).find(what) != std::string::npos;
}

struct Image {
  std::vector<unsigned char> bytes;
  aerial_image_view v{};
  Image(int w, int h, int format) {
    const int bpp = aerial_pixel_format_bytes(format);
    bytes.assign(static_cast<std::size_t>(w) * h * bpp, 0);
    v.data = bytes.data();
    v.width = w;
    v.height = h;
    v.stride_bytes = static_cast<int64_t>(w) * bpp;
    v.format = format;
    v.transfer = format == AERIAL_PIXEL_RGB8 ? AERIAL_TRANSFER_SRGB : AERIAL_TRANSFER_LINEAR;
  }
  float* f() { return reinterpret_cast<float*>(bytes.data()); }
};

bool all_finite(Image& im) {
  const std::size_t n = im.bytes.size() / sizeof(float);
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(im.f()[i])) return false;
  return true;
}

struct Render : ::testing::Test {
  aerial_context* ctx = nullptr;
  aerial_atmosphere atm{};
  Image src{16, 16, AERIAL_PIXEL_RGB32F}, depth{16, 16, AERIAL_PIXEL_R32F},
      dst{16, 16, AERIAL_PIXEL_RGB32F};
  aerial_render_options o{};
  void SetUp() override {
    ASSERT_EQ(aerial_context_create(nullptr, &ctx), AERIAL_OK);
    aerial_atmosphere_defaults(&atm);
    atm.turbidity = 3;
    for (int i = 0; i < 16 * 16 * 3; ++i) src.f()[i] = 0.5f;
    for (int i = 0; i < 16 * 16; ++i) depth.f()[i] = 1000.0f + 100.0f * i;
    aerial_render_options_defaults(&o);
  }
  void TearDown() override { aerial_context_destroy(ctx); }
};

// ---- row 6 ----------------------------------------------------------------------------------
TEST_F(Render, AirlightAboveFltMaxRefused) {
  o.airlight_rgb[0] = 1e39;
  EXPECT_EQ(aerial_apply(ctx, &atm, &src.v, &depth.v, &dst.v, &o, nullptr),
            AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(message_has("airlight_rgb[0]")) << aerial_last_error();
  EXPECT_EQ(aerial_remove(ctx, &atm, &src.v, &depth.v, &dst.v, &o, nullptr),
            AERIAL_ERROR_INVALID_ARGUMENT);
  o.airlight_rgb[0] = FLT_MAX;  // the largest float is still accepted
  EXPECT_EQ(aerial_apply(ctx, &atm, &src.v, &depth.v, &dst.v, &o, nullptr), AERIAL_OK)
      << aerial_last_error();
  EXPECT_TRUE(all_finite(dst));
}

TEST_F(Render, TinyRemoveFloorRefused) {
  for (double floor : {1e-45, 1e-46, 1e-7}) {
    for (int exact : {0, 1}) {
      o.remove_gamma_floor = floor;
      o.exact = exact;
      EXPECT_EQ(aerial_remove(ctx, &atm, &src.v, &depth.v, &dst.v, &o, nullptr),
                AERIAL_ERROR_INVALID_ARGUMENT)
          << floor;
      EXPECT_TRUE(message_has("remove_gamma_floor")) << aerial_last_error();
    }
  }
  o.remove_gamma_floor = 1e-6;
  o.exact = 1;
  EXPECT_EQ(aerial_remove(ctx, &atm, &src.v, &depth.v, &dst.v, &o, nullptr), AERIAL_OK)
      << aerial_last_error();
  EXPECT_TRUE(all_finite(dst));
}

TEST_F(Render, TransferFromTinyAirlightRefused) {
  aerial_atmosphere to = atm;
  to.turbidity = 6;
  for (int c = 0; c < 3; ++c) o.airlight_rgb[c] = 1e-300;
  EXPECT_EQ(aerial_transfer(ctx, &atm, &to, &src.v, &depth.v, &dst.v, &o, nullptr),
            AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(message_has("airlight_rgb[0]")) << aerial_last_error();
  for (int c = 0; c < 3; ++c) o.airlight_rgb[c] = 1e-20;  // a normal float, but a gain of 1e20
  for (int c = 0; c < 3; ++c) o.target_airlight_rgb[c] = 1e12;
  EXPECT_EQ(aerial_transfer(ctx, &atm, &to, &src.v, &depth.v, &dst.v, &o, nullptr),
            AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(message_has("gain")) << aerial_last_error();
  for (int c = 0; c < 3; ++c) o.airlight_rgb[c] = o.target_airlight_rgb[c] = 0.8;
  EXPECT_EQ(aerial_transfer(ctx, &atm, &to, &src.v, &depth.v, &dst.v, &o, nullptr), AERIAL_OK)
      << aerial_last_error();
  EXPECT_TRUE(all_finite(dst));
}

TEST(SkyRender, HugeExposureRefused) {
  Image im(32, 32, AERIAL_PIXEL_RGB32F);
  aerial_sky_render_desc d;
  aerial_sky_render_desc_defaults(&d);
  d.exposure = 1e39;
  EXPECT_EQ(aerial_sky_render(&d, &im.v, nullptr), AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(message_has("exposure")) << aerial_last_error();
  d.exposure = 1e30;
  EXPECT_EQ(aerial_sky_render(&d, &im.v, nullptr), AERIAL_OK) << aerial_last_error();
  EXPECT_TRUE(all_finite(im));
}

// ---- row 8 ----------------------------------------------------------------------------------
aerial_status estimate(Image& sky, aerial_estimate_result* r,
                       aerial_estimate_options* o = nullptr) {
  aerial_projection p;
  aerial_projection_defaults(&p);
  p.width = sky.v.width;
  p.height = sky.v.height;
  aerial_estimate_result_defaults(r);
  return aerial_estimate_turbidity(&sky.v, &p, kSun, o, r);
}

void expect_no_structure(const aerial_estimate_result& r, const char* what) {
  EXPECT_TRUE(r.flags & AERIAL_ESTIMATE_NO_STRUCTURE) << what << " flags 0x" << std::hex << r.flags;
  EXPECT_TRUE(r.flags & AERIAL_ESTIMATE_POOR_FIT) << what;
  EXPECT_NE(r.termination, AERIAL_TERMINATION_CONVERGED) << what;
  EXPECT_TRUE(std::isinf(r.turbidity_sigma)) << what << " sigma " << r.turbidity_sigma;
  EXPECT_TRUE(std::isinf(r.attenuation_turbidity_sigma)) << what;
  EXPECT_TRUE(message_has("structure")) << what << ": " << aerial_last_error();
}

TEST(NoStructure, UniformGreySky) {
  Image sky(192, 192, AERIAL_PIXEL_RGB8);
  std::fill(sky.bytes.begin(), sky.bytes.end(), 128);
  aerial_estimate_result r;
  ASSERT_EQ(estimate(sky, &r), AERIAL_OK) << aerial_last_error();
  expect_no_structure(r, "uniform");
}

TEST(NoStructure, RandomNoiseSky) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    Image sky(192, 192, AERIAL_PIXEL_RGB8);
    std::mt19937 g(seed);
    std::uniform_int_distribution<int> u(20, 249);
    for (auto& b : sky.bytes) b = static_cast<unsigned char>(u(g));
    aerial_estimate_result r;
    ASSERT_EQ(estimate(sky, &r), AERIAL_OK) << aerial_last_error();
    expect_no_structure(r, "noise");
  }
}

TEST(NoStructure, TwoByTwoSky) {
  Image sky(2, 2, AERIAL_PIXEL_RGB8);
  const unsigned char px[12] = {100, 120, 200, 90, 110, 190, 80, 100, 180, 70, 90, 170};
  std::copy(px, px + 12, sky.bytes.begin());
  aerial_estimate_result r;
  ASSERT_EQ(estimate(sky, &r), AERIAL_OK) << aerial_last_error();
  expect_no_structure(r, "2x2");
}

TEST(NoStructure, ExplicitSamplesFromFewDirections) {
  // 60 samples drawn from 3 directions only: the fit is exact and its σ claims ~0.
  std::vector<aerial_direction> d;
  std::vector<double> y;
  for (int i = 0; i < 60; ++i) {
    d.push_back({(20.0 + 20 * (i % 3)) * kDeg, (60.0 * (i % 3)) * kDeg});
    y.push_back(1.0 + 0.3 * (i % 3));
  }
  aerial_estimate_result r;
  aerial_estimate_result_defaults(&r);
  ASSERT_EQ(aerial_estimate_turbidity_samples(d.data(), y.data(), 60, kSun, nullptr, &r), AERIAL_OK)
      << aerial_last_error();
  expect_no_structure(r, "3 directions");
}

TEST(NoStructure, ModelSkyStillConverges) {
  Image sky(192, 192, AERIAL_PIXEL_RGB32F);
  aerial_sky_render_desc d;
  aerial_sky_render_desc_defaults(&d);
  d.turbidity = 4;
  d.sun = kSun;
  ASSERT_EQ(aerial_sky_render(&d, &sky.v, nullptr), AERIAL_OK);
  aerial_estimate_result r;
  ASSERT_EQ(estimate(sky, &r), AERIAL_OK) << aerial_last_error();
  EXPECT_EQ(r.termination, AERIAL_TERMINATION_CONVERGED);
  EXPECT_FALSE(r.flags & AERIAL_ESTIMATE_NO_STRUCTURE);
  EXPECT_NEAR(r.turbidity, 4.0, 0.05);
  EXPECT_TRUE(std::isfinite(r.turbidity_sigma));
}

TEST(NoStructure, TruncatedJpegRefused) {
  Image sky(160, 160, AERIAL_PIXEL_RGB8);
  aerial_sky_render_desc d;
  aerial_sky_render_desc_defaults(&d);
  d.sun = kSun;
  ASSERT_EQ(aerial_sky_render(&d, &sky.v, nullptr), AERIAL_OK);
  const std::string full = std::string(AERIAL_BINARY_DIR) + "/hardening_full.jpg";
  const std::string cut = std::string(AERIAL_BINARY_DIR) + "/hardening_cut.jpg";
  ASSERT_EQ(aerial_image_save(full.c_str(), &sky.v, nullptr), AERIAL_OK) << aerial_last_error();
  std::FILE* f = std::fopen(full.c_str(), "rb");
  ASSERT_TRUE(f);
  std::vector<unsigned char> b(1 << 20);
  b.resize(std::fread(b.data(), 1, b.size(), f));
  std::fclose(f);
  ASSERT_GT(b.size(), 2000u);
  f = std::fopen(cut.c_str(), "wb");
  ASSERT_TRUE(f);
  std::fwrite(b.data(), 1, b.size() * 2 / 3, f);
  std::fclose(f);
  aerial_image_view v{};
  ASSERT_EQ(aerial_image_load(full.c_str(), &v), AERIAL_OK) << aerial_last_error();
  aerial_image_free(&v);
  EXPECT_EQ(aerial_image_load(cut.c_str(), &v), AERIAL_ERROR_PARSE);
  EXPECT_TRUE(message_has("hardening_cut.jpg")) << aerial_last_error();
  EXPECT_TRUE(message_has("truncated")) << aerial_last_error();
  std::remove(full.c_str());
  std::remove(cut.c_str());
}

// ---- row 9 ----------------------------------------------------------------------------------
struct Track : ::testing::Test {
  aerial_context* ctx = nullptr;
  aerial_tracker* tr = nullptr;
  Image sky{128, 128, AERIAL_PIXEL_RGB32F};
  aerial_projection p{};
  void SetUp() override {
    ASSERT_EQ(aerial_context_create(nullptr, &ctx), AERIAL_OK);
    aerial_sky_render_desc d;
    aerial_sky_render_desc_defaults(&d);
    d.turbidity = 3;
    d.sun = kSun;
    ASSERT_EQ(aerial_sky_render(&d, &sky.v, nullptr), AERIAL_OK);
    aerial_projection_defaults(&p);
    p.width = p.height = 128;
  }
  void make(const aerial_tracker_options* o) {
    ASSERT_EQ(aerial_tracker_create(ctx, o, &tr), AERIAL_OK) << aerial_last_error();
  }
  aerial_status update(double t, aerial_tracker_result* r) {
    aerial_tracker_result_defaults(r);
    return aerial_tracker_update(tr, &sky.v, &p, kSun, t, nullptr, r);
  }
  void TearDown() override {
    aerial_tracker_destroy(tr);
    aerial_context_destroy(ctx);
  }
};

TEST_F(Track, OverflowingTimeStepResetsInsteadOfPoisoning) {
  make(nullptr);
  aerial_tracker_result r;
  ASSERT_EQ(update(-1.7e308, &r), AERIAL_OK) << aerial_last_error();
  EXPECT_EQ(update(1.7e308, &r), AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(message_has("time_s")) << aerial_last_error();
  EXPECT_TRUE(message_has("reset")) << aerial_last_error();
  for (double t : {1.7e308, 1.7e308 + 1e293, 1.71e308}) {
    ASSERT_EQ(update(t, &r), AERIAL_OK) << t << ": " << aerial_last_error();
    EXPECT_TRUE(std::isfinite(r.turbidity)) << t;
    EXPECT_TRUE(std::isfinite(r.turbidity_sigma)) << t;
    EXPECT_NEAR(r.turbidity, 3.0, 0.05);
  }
}

TEST_F(Track, HugeProcessNoiseAndGapsStayFinite) {
  aerial_tracker_options o;
  aerial_tracker_options_defaults(&o);
  o.process_noise_per_sqrt_s = 100;  // the largest allowed
  o.max_skip_s = 1e9;
  make(&o);
  aerial_tracker_result r;
  double t = 0;
  for (double step : {0.0, 1e300, 1e307, 1e307, 1.0}) {
    t += step;
    ASSERT_EQ(update(t, &r), AERIAL_OK) << t << ": " << aerial_last_error();
    EXPECT_TRUE(std::isfinite(r.turbidity)) << t;
    EXPECT_TRUE(std::isfinite(r.turbidity_sigma)) << t;
    EXPECT_NEAR(r.turbidity, 3.0, 0.05) << t;
  }
}

TEST_F(Track, SkyWithoutStructureIsNotFused) {
  make(nullptr);
  aerial_tracker_result r;
  ASSERT_EQ(update(0.0, &r), AERIAL_OK) << aerial_last_error();
  const double t0 = r.turbidity;
  std::mt19937 g(5);
  std::uniform_real_distribution<float> u(0.05f, 0.95f);
  for (std::size_t i = 0; i < sky.bytes.size() / 4; ++i) sky.f()[i] = u(g);
  ASSERT_EQ(update(1.0, &r), AERIAL_OK) << aerial_last_error();
  EXPECT_FALSE(r.estimated);
  EXPECT_TRUE(std::isfinite(r.turbidity_sigma));
  EXPECT_EQ(r.turbidity, t0);
}

// ---- row 10 ---------------------------------------------------------------------------------
TEST(Saturation, HugeSaturationLevelRejectsNothing) {
  Image sky(160, 160, AERIAL_PIXEL_RGB8);
  aerial_sky_render_desc d;
  aerial_sky_render_desc_defaults(&d);
  d.sun = kSun;
  d.turbidity = 3;
  ASSERT_EQ(aerial_sky_render(&d, &sky.v, nullptr), AERIAL_OK);
  aerial_estimate_options o;
  aerial_estimate_options_defaults(&o);
  aerial_estimate_result base, r;
  o.saturation_level = 1.5;
  ASSERT_EQ(estimate(sky, &base, &o), AERIAL_OK) << aerial_last_error();
  for (double level : {8.4e6, 1e10, 1e300}) {
    o.saturation_level = level;
    ASSERT_EQ(estimate(sky, &r, &o), AERIAL_OK) << level << ": " << aerial_last_error();
    EXPECT_EQ(r.turbidity, base.turbidity) << level;
    EXPECT_EQ(r.samples_used, base.samples_used) << level;
  }
}
}  // namespace
