// Numbers at the edges of double's range in text inputs and options, through the public header:
// camera CSV sensitivities near DBL_MAX give the same Γ as ordinary ones (Γ_c is a ratio, so q_c's
// scale must not matter), subnormal cells are finite numbers, a UTF-8 byte-order mark before the
// header is skipped, a cell beyond double's range is named as such, and a huge luminance weight is
// refused naming luminance_weights and its value.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "aerial/aerial.h"

namespace {

// Relative agreement of Γ from the same table at different scales: the CSV values are scaled by
// a power of ten in decimal, so after the division by each channel's peak they differ from the
// unscaled ones by a few ulps; the sums over the grid keep that at the level of 1e-15.
constexpr double kScaleInvarianceTolerance = 1e-12;

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/aerial_input_numbers_" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// A smooth three-channel sensitivity over 380–780 nm, every value multiplied by `scale` (written
// with 17 digits, so that e.g. 0.5e308 stays finite).
std::string camera_csv(double scale, const char* prefix = "") {
  std::ostringstream os;
  os.precision(17);
  os << prefix << "wavelength_nm,r,g,b\n";
  for (int wl = 380; wl <= 780; wl += 10) {
    const double x = (wl - 380) / 400.0;
    const double r = std::exp(-std::pow((x - 0.75) / 0.15, 2));
    const double g = std::exp(-std::pow((x - 0.45) / 0.15, 2));
    const double b = std::exp(-std::pow((x - 0.2) / 0.12, 2));
    os << wl << "," << r * scale << "," << g * scale << "," << b * scale << "\n";
  }
  return os.str();
}

class InputNumbers : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(aerial_context_create(nullptr, &ctx), AERIAL_OK);
    ASSERT_EQ(aerial_atmosphere_defaults(&atm), AERIAL_OK);
    atm.turbidity = 3.0;
  }
  void TearDown() override { aerial_context_destroy(ctx); }
  // Γ (r, g, b) at 1 km and 10 km through the camera in `path`.
  std::vector<double> gamma_of(const std::string& path) {
    EXPECT_EQ(aerial_context_load_camera_csv(ctx, path.c_str()), AERIAL_OK) << aerial_last_error();
    const double d[2] = {1000.0, 10000.0};
    std::vector<double> g(6, -1.0);
    EXPECT_EQ(aerial_attenuation_compute(ctx, &atm, 0.0, d, 2, g.data()), AERIAL_OK)
        << aerial_last_error();
    return g;
  }
  aerial_context* ctx = nullptr;
  aerial_atmosphere atm{};
};

TEST_F(InputNumbers, CameraCsvScaleDoesNotChangeGamma) {
  const std::vector<double> ref = gamma_of(write_file("unit.csv", camera_csv(1.0)));
  for (double v : ref) ASSERT_TRUE(v > 0.0 && v < 1.0) << v;
  // 1e308 overflowed the weighted sums (Γ = 0 at 1 km), 1e300 did not (0.795)
  for (double scale : {1e300, 1e308, 1.7e308, 1e-300}) {
    char name[64];
    std::snprintf(name, sizeof name, "scaled_%g.csv", scale);
    const std::vector<double> g = gamma_of(write_file(name, camera_csv(scale)));
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR(g[i] / ref[i], 1.0, kScaleInvarianceTolerance)
          << "scale " << scale << ": Γ[" << i << "] = " << g[i] << ", unit scale " << ref[i];
  }
}

TEST_F(InputNumbers, SubnormalCellsAreFiniteNumbers) {
  // a subnormal sensitivity (strtod reports ERANGE for it) is a finite value, as 0 would be
  std::string text = camera_csv(1.0);
  const std::size_t at = text.find("\n780,");
  ASSERT_NE(at, std::string::npos);
  text = text.substr(0, at) + "\n780,4.9e-324,1e-310,0\n";
  const std::string path = write_file("subnormal.csv", text);
  ASSERT_EQ(aerial_context_load_camera_csv(ctx, path.c_str()), AERIAL_OK) << aerial_last_error();
  // beyond double's range: named as out of range, not as "not a number"
  const std::string big = write_file("big.csv", text.substr(0, at) + "\n780,1e999,1,1\n");
  EXPECT_EQ(aerial_context_load_camera_csv(ctx, big.c_str()), AERIAL_ERROR_PARSE);
  EXPECT_NE(std::string(aerial_last_error()).find("'1e999' is beyond the range of a double"),
            std::string::npos)
      << aerial_last_error();
}

TEST_F(InputNumbers, Utf8ByteOrderMarkIsSkipped) {
  const std::vector<double> ref = gamma_of(write_file("plain.csv", camera_csv(1.0)));
  const std::vector<double> g = gamma_of(write_file("bom.csv", camera_csv(1.0, "\xEF\xBB\xBF")));
  for (int i = 0; i < 6; ++i) EXPECT_EQ(g[i], ref[i]) << i;
  // only at the very start: elsewhere it is part of a cell, and the message shows its bytes' cell
  const std::string mid = write_file("bom_mid.csv", camera_csv(1.0, "\n\xEF\xBB\xBF"));
  EXPECT_EQ(aerial_context_load_camera_csv(ctx, mid.c_str()), AERIAL_ERROR_PARSE);
}

TEST_F(InputNumbers, HugeLuminanceWeightIsNamed) {
  enum { kSize = 64 };
  std::vector<float> sky(kSize * kSize * 3);
  aerial_image_view v{};
  v.data = sky.data();
  v.width = v.height = kSize;
  v.stride_bytes = kSize * 3 * sizeof(float);
  v.format = AERIAL_PIXEL_FORMAT_RGB32F;
  v.transfer = AERIAL_TRANSFER_FUNCTION_LINEAR;
  aerial_sky_render_desc d;
  aerial_sky_render_desc_defaults(&d);
  ASSERT_EQ(aerial_sky_render(&d, &v, nullptr), AERIAL_OK) << aerial_last_error();
  aerial_projection p;
  aerial_projection_defaults(&p);
  p.width = p.height = kSize;
  aerial_estimate_options o;
  aerial_estimate_options_defaults(&o);
  o.luminance_weights[0] = 1e300;
  aerial_estimate_result r;
  aerial_estimate_result_defaults(&r);
  EXPECT_EQ(aerial_turbidity_estimate(&v, &p, d.sun, &o, &r), AERIAL_ERROR_INVALID_ARGUMENT);
  const std::string msg = aerial_last_error();
  EXPECT_NE(msg.find("luminance_weights[0] = 1.0000000000000001e+300"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("luminance_sigma"), std::string::npos) << msg;
}

}  // namespace
