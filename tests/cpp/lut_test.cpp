// Attenuation textures: mapping round trips and the bilinear-lookup accuracy promise (≤ 1/1024).
#include "core/render/lut.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/common/error.hpp"
#include "core/render/attenuation.hpp"
#include "core/spectral/sensitivity.hpp"

using namespace aerial;

namespace {

// The promise of aerial.h: a bilinear sampler on the default-resolution float LUT is within
// 1/1024 of the exact Γ (8-bit displays resolve 1/255; 1/1024 leaves 2 bits of margin).
constexpr double kLookupTolerance = 1.0 / 1024;

struct Worst {
  double err = 0, s = 0, p = 0;
};

// Probes between texels (odd fractions) and on them, over the whole range.
Worst worst_error(const LutDesc& d, const Atmosphere& base, const CameraResponse& r) {
  std::vector<float> tex(lut_size_bytes(d) / sizeof(float));
  fill_lut(r, base, d, tex.data());
  Worst w;
  const int rows = lut_rows(d);
  for (int yi = 0; yi <= 4 * (rows - 1); ++yi) {
    const double y = rows > 1 ? yi * 0.25 + (yi % 4 ? 0.0137 : 0.0) : 0.0;
    if (y > rows - 1) continue;
    const double p = lut_row_parameter(d, y);
    Atmosphere a = base;
    double elevation = 0;
    if (d.layout == LutLayout::DistanceTurbidity) a.turbidity = p;
    if (d.layout == LutLayout::DistanceElevation) elevation = p;
    const AttenuationModel exact(r, a);
    for (int xi = 0; xi <= 8 * (d.width - 1); ++xi) {
      const double x = xi * 0.125 + (xi % 8 ? 0.0071 : 0.0);
      if (x > d.width - 1) continue;
      const double s = lut_column_distance_m(d, x);
      const auto g = exact.gamma(s, elevation);
      const auto l = sample_lut(d, tex.data(), s, p);
      for (int c = 0; c < 3; ++c) {
        const double e = std::fabs(g[c] - l[c]);
        if (e > w.err) w = {e, s, p};
      }
    }
    if (rows == 1) break;
  }
  return w;
}

}  // namespace

TEST(LutMapping, RoundTrips) {
  LutDesc d;
  d.layout = LutLayout::DistanceTurbidity;
  for (double x : {0.0, 1.0, 17.3, 254.9, 255.0})
    EXPECT_NEAR(lut_distance_column(d, lut_column_distance_m(d, x)), x, 1e-9);
  for (double y : {0.0, 0.5, 31.7, 63.0})
    EXPECT_NEAR(lut_parameter_row(d, lut_row_parameter(d, y)), y, 1e-9);
  EXPECT_DOUBLE_EQ(lut_row_parameter(d, 0), d.turbidity_min);
  EXPECT_NEAR(lut_row_parameter(d, 63), d.turbidity_max, 1e-12);
  EXPECT_DOUBLE_EQ(lut_column_distance_m(d, 255), d.max_distance_m);
  d.layout = LutLayout::DistanceElevation;
  EXPECT_NEAR(lut_row_parameter(d, 63), M_PI / 2, 1e-12);
}

TEST(LutAccuracy, DistanceLayoutDefaultResolution) {
  LutDesc d;  // 256 wide, 100 km
  for (const char* cam : {"srgb", "canon-eos-5d-mark-ii", "nikon-d5100"}) {
    const CameraResponse r = make_response(builtin_camera(cam), make_grid(5));
    for (double T : {1.0, 2.0, 5.0, 10.0, 20.0})
      for (double h0 : {0.0, 2000.0}) {
        const Worst w = worst_error(d, Atmosphere{T, h0, ScatteringModel::Morales2014}, r);
        EXPECT_LE(w.err, kLookupTolerance) << cam << " T=" << T << " h0=" << h0 << " at s=" << w.s;
      }
  }
}

TEST(LutAccuracy, DistanceTurbidityLayoutDefaultResolution) {
  LutDesc d;
  d.layout = LutLayout::DistanceTurbidity;  // 256×64, T ∈ [1, 20], 100 km
  for (const char* cam : {"srgb", "nikon-d5100"})
    for (double h0 : {0.0, 2000.0}) {
      const CameraResponse r = make_response(builtin_camera(cam), make_grid(5));
      const Worst w = worst_error(d, Atmosphere{1.0, h0, ScatteringModel::Morales2014}, r);
      EXPECT_LE(w.err, kLookupTolerance) << cam << " h0=" << h0 << " at s=" << w.s << " T=" << w.p;
    }
}

TEST(LutAccuracy, DistanceElevationLayoutDefaultResolution) {
  LutDesc d;
  d.layout = LutLayout::DistanceElevation;  // 256×64, α ∈ [0, π/2], 100 km
  const CameraResponse r = make_response(builtin_camera("srgb"), make_grid(5));
  for (double T : {1.0, 2.0, 5.0, 10.0, 20.0}) {
    const Worst w = worst_error(d, Atmosphere{T, 0.0, ScatteringModel::Morales2014}, r);
    EXPECT_LE(w.err, kLookupTolerance) << "T=" << T << " at s=" << w.s << " alpha=" << w.p;
  }
}

TEST(LutFill, HalfMatchesFloatWithinHalfPrecision) {
  LutDesc f;
  LutDesc h = f;
  h.format = TexelFormat::Rgba16f;
  const CameraResponse r = make_response(builtin_camera("srgb"), make_grid(5));
  const Atmosphere a{3.0, 0, ScatteringModel::Morales2014};
  std::vector<float> tf(lut_size_bytes(f) / 4);
  std::vector<std::uint16_t> th(lut_size_bytes(h) / 2);
  fill_lut(r, a, f, tf.data());
  fill_lut(r, a, h, th.data());
  for (double s = 0; s <= 1e5; s += 777) {
    const auto a1 = sample_lut(f, tf.data(), s, 0);
    const auto a2 = sample_lut(h, th.data(), s, 0);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a1[c], a2[c], 1.0 / 2048);  // half: 11-bit mantissa
  }
}

TEST(LutFill, RejectsBadDescriptors) {
  LutDesc d;
  d.width = 1;
  EXPECT_THROW(check_lut_desc(d), Error);
  d = LutDesc{};
  d.max_distance_m = NAN;
  EXPECT_THROW(check_lut_desc(d), Error);
  d = LutDesc{};
  d.layout = LutLayout::DistanceTurbidity;
  d.turbidity_min = 0.5;
  EXPECT_THROW(check_lut_desc(d), Error);
  d.turbidity_min = 5;
  d.turbidity_max = 4;
  EXPECT_THROW(check_lut_desc(d), Error);
}
