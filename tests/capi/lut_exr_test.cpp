// The LUT EXR cannot be read wrong: the header carries the descriptor
// (aerial.* attributes), and the row order is stated and selectable. A loader that puts scanline 0
// at the bottom of the texture (three.js's EXRLoader: its output row k is scanline H−1−k, and the
// texture's v = 0 is output row 0) reads a default (top-down) file with T_min and T_max swapped;
// with row_order = AERIAL_LUT_ROW_ORDER_BOTTOM_UP the same loader sees T_min at v = 0, so the
// shader's aerial_lut_uv() (the top-down v) gives the right Γ.
#include <OpenEXR/ImfFloatAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

#include "aerial/aerial.h"

namespace {

struct Texture {
  int w = 0, h = 0;
  std::vector<float> rgba;  // row 0 = the texture's v = 0
  // Bilinear sample at normalised (u, v), clamp-to-edge, as a GPU sampler.
  double sample(double u, double v, int c) const {
    const double x = std::fmin(std::fmax(u * w - 0.5, 0.0), w - 1.0);
    const double y = std::fmin(std::fmax(v * h - 0.5, 0.0), h - 1.0);
    const int x0 = std::min(static_cast<int>(x), w - 2), y0 = std::min(static_cast<int>(y), h - 2);
    const double fx = x - x0, fy = y - y0;
    auto t = [&](int xi, int yi) { return rgba[4 * (static_cast<size_t>(yi) * w + xi) + c]; };
    return (t(x0, y0) * (1 - fx) + t(x0 + 1, y0) * fx) * (1 - fy) +
           (t(x0, y0 + 1) * (1 - fx) + t(x0 + 1, y0 + 1) * fx) * fy;
  }
};

// Reads the EXR's pixels: scanline 0 first (top-down, OpenEXR's own order), or reversed as a
// bottom-up loader stores them.
Texture read_pixels(const std::string& path, bool bottom_up) {
  Imf::InputFile file(path.c_str());
  const Imath::Box2i dw = file.header().dataWindow();
  Texture t;
  t.w = dw.max.x - dw.min.x + 1;
  t.h = dw.max.y - dw.min.y + 1;
  std::vector<float> scan(static_cast<size_t>(t.w) * t.h * 4);
  Imf::FrameBuffer fb;
  const char* names[4] = {"R", "G", "B", "A"};
  for (int c = 0; c < 4; ++c)
    fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, scan.data() + c, dw, 4 * sizeof(float),
                                         4 * sizeof(float) * t.w));
  file.setFrameBuffer(fb);
  file.readPixels(dw.min.y, dw.max.y);
  t.rgba.resize(scan.size());
  for (int k = 0; k < t.h; ++k) {
    const int scanline = bottom_up ? t.h - 1 - k : k;
    std::copy(scan.begin() + 4 * static_cast<size_t>(scanline) * t.w,
              scan.begin() + 4 * static_cast<size_t>(scanline + 1) * t.w,
              t.rgba.begin() + 4 * static_cast<size_t>(k) * t.w);
  }
  return t;
}

std::string str_attr(const Imf::Header& h, const char* n) {
  const auto* a = h.findTypedAttribute<Imf::StringAttribute>(n);
  EXPECT_NE(a, nullptr) << n;
  return a ? a->value() : std::string();
}
float float_attr(const Imf::Header& h, const char* n) {
  const auto* a = h.findTypedAttribute<Imf::FloatAttribute>(n);
  EXPECT_NE(a, nullptr) << n;
  return a ? a->value() : NAN;
}
int int_attr(const Imf::Header& h, const char* n) {
  const auto* a = h.findTypedAttribute<Imf::IntAttribute>(n);
  EXPECT_NE(a, nullptr) << n;
  return a ? a->value() : -1;
}

class LutExr : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(aerial_context_create(nullptr, &ctx), AERIAL_OK);
    aerial_atmosphere_defaults(&atm);
    aerial_lut_desc_defaults(&desc);
    desc.layout = AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY;
    desc.width = 256;
    desc.height = 64;
    desc.turbidity_min = 1.0;
    desc.turbidity_max = 20.0;
  }
  void TearDown() override { aerial_context_destroy(ctx); }
  std::string write(const aerial_lut_desc& d, const char* name) {
    uint64_t bytes = 0;
    EXPECT_EQ(aerial_lut_size_bytes(&d, &bytes), AERIAL_OK);
    std::vector<unsigned char> texels(bytes);
    EXPECT_EQ(aerial_lut_fill(ctx, &atm, &d, texels.data(), bytes), AERIAL_OK);
    const std::string path = std::string(::testing::TempDir()) + "aerial_lut_exr_" + name + ".exr";
    EXPECT_EQ(aerial_lut_write_exr(&d, texels.data(), path.c_str()), AERIAL_OK)
        << aerial_last_error();
    return path;
  }
  double exact(double s, double T) {
    aerial_atmosphere a = atm;
    a.turbidity = T;
    double g[3];
    EXPECT_EQ(aerial_attenuation_compute(ctx, &a, 0.0, &s, 1, g), AERIAL_OK);
    return g[1];
  }
  aerial_context* ctx = nullptr;
  aerial_atmosphere atm{};
  aerial_lut_desc desc{};
};

TEST_F(LutExr, DefaultIsTopDown) {
  aerial_lut_desc d;
  aerial_lut_desc_defaults(&d);
  EXPECT_EQ(d.row_order, AERIAL_LUT_ROW_ORDER_TOP_DOWN);
  EXPECT_EQ(d.struct_size, sizeof(aerial_lut_desc));
}

TEST_F(LutExr, HeaderCarriesEveryAttribute) {
  for (int order : {AERIAL_LUT_ROW_ORDER_TOP_DOWN, AERIAL_LUT_ROW_ORDER_BOTTOM_UP}) {
    aerial_lut_desc d = desc;
    d.row_order = order;
    const std::string path = write(d, order ? "attr_bu" : "attr_td");
    Imf::InputFile file(path.c_str());
    const Imf::Header& h = file.header();
    EXPECT_EQ(str_attr(h, "aerial.layout"), "distance-turbidity");
    EXPECT_EQ(int_attr(h, "aerial.width"), 256);
    EXPECT_EQ(int_attr(h, "aerial.height"), 64);
    EXPECT_EQ(float_attr(h, "aerial.maxDistanceM"), 100000.0f);
    EXPECT_EQ(float_attr(h, "aerial.turbidityMin"), 1.0f);
    EXPECT_EQ(float_attr(h, "aerial.turbidityMax"), 20.0f);
    EXPECT_TRUE(h.find("aerial.elevationMinRad") == h.end());
    const std::string mapping = str_attr(h, "aerial.mapping");
    EXPECT_EQ(mapping.rfind("cbrt-distance/log-turbidity: u=cbrt(s/s_max)", 0), 0u) << mapping;
    EXPECT_NE(mapping.find("eps=0.25"), std::string::npos) << mapping;
    const std::string rows = str_attr(h, "aerial.rowOrder");
    if (order == AERIAL_LUT_ROW_ORDER_TOP_DOWN)
      EXPECT_EQ(rows.rfind("top-down: scanline 0 is row 0 = T_min", 0), 0u) << rows;
    else
      EXPECT_EQ(rows.rfind("bottom-up: scanline 0 is row H-1 = T_max", 0), 0u) << rows;
    EXPECT_EQ(str_attr(h, "aerial.textureFormat"), "rgba32f");
    EXPECT_EQ(str_attr(h, "aerial.version"), aerial_version_string());
    EXPECT_EQ(h.dataWindow().max.x + 1, 256);
    EXPECT_EQ(h.dataWindow().max.y + 1, 64);
    std::remove(path.c_str());
  }
  // distance-elevation: the elevation range instead of the turbidity range.
  aerial_lut_desc d = desc;
  d.layout = AERIAL_LUT_LAYOUT_DISTANCE_ELEVATION;
  d.elevation_min_rad = -0.1;
  d.elevation_max_rad = 1.0;
  const std::string path = write(d, "attr_el");
  Imf::InputFile file(path.c_str());
  const Imf::Header& h = file.header();
  EXPECT_EQ(str_attr(h, "aerial.layout"), "distance-elevation");
  EXPECT_EQ(float_attr(h, "aerial.elevationMinRad"), -0.1f);
  EXPECT_EQ(float_attr(h, "aerial.elevationMaxRad"), 1.0f);
  EXPECT_TRUE(h.find("aerial.turbidityMin") == h.end());
  EXPECT_EQ(
      str_attr(h, "aerial.rowOrder").rfind("top-down: scanline 0 is row 0 = elevation min", 0), 0u);
  EXPECT_EQ(str_attr(h, "aerial.mapping").rfind("cbrt-distance/sqrt-elevation:", 0), 0u);
  std::remove(path.c_str());
}

// Γ at 10 km for T_min and T_max, read as a top-down and as a bottom-up loader would.
TEST_F(LutExr, BottomUpLoaderNeedsTheBottomUpOption) {
  aerial_lut_desc bu = desc;
  bu.row_order = AERIAL_LUT_ROW_ORDER_BOTTOM_UP;
  const std::string td_path = write(desc, "td"), bu_path = write(bu, "bu");
  const Texture td_read_td = read_pixels(td_path, false);  // OpenEXR order, default file
  const Texture bu_read_td = read_pixels(td_path, true);   // three.js order, default file
  const Texture bu_read_bu = read_pixels(bu_path, true);   // three.js order, --bottom-up file
  const double s = 10000.0;
  for (double T : {desc.turbidity_min, desc.turbidity_max}) {
    double u, v;  // the shader's aerial_lut_uv() = params_to_uv of the top-down descriptor
    ASSERT_EQ(aerial_lut_params_to_uv(&desc, s, T, &u, &v), AERIAL_OK);
    const double want = exact(s, T);
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(bu_read_bu.sample(u, v, c), td_read_td.sample(u, v, c)) << "T " << T << " c " << c;
    EXPECT_NEAR(td_read_td.sample(u, v, 1), want, 2.0 / 1024) << "T " << T;
    EXPECT_NEAR(bu_read_bu.sample(u, v, 1), want, 2.0 / 1024) << "T " << T;
    // Without the option the bottom-up reading is wrong: row 0 of its texture is T_max, so at
    // T_min it returns Γ(T_max) and the other way round (0.005 instead of 0.577).
    const double other =
        exact(s, T == desc.turbidity_min ? desc.turbidity_max : desc.turbidity_min);
    EXPECT_NEAR(bu_read_td.sample(u, v, 1), other, 2.0 / 1024) << "T " << T;
    EXPECT_GT(std::fabs(bu_read_td.sample(u, v, 1) - want), 0.3) << "T " << T;
    // A bottom-up file read top-down (or its buffer uploaded as is) needs 1 − v, which is what
    // aerial_lut_params_to_uv() gives for the bottom-up descriptor.
    double ub, vb;
    ASSERT_EQ(aerial_lut_params_to_uv(&bu, s, T, &ub, &vb), AERIAL_OK);
    EXPECT_NEAR(vb, 1.0 - v, 1e-12);
    const Texture td_read_bu = read_pixels(bu_path, false);
    EXPECT_EQ(td_read_bu.sample(ub, vb, 1), td_read_td.sample(u, v, 1));
  }
  // texel_to_params counts buffer rows (= scanlines): row 0 of the bottom-up buffer is T_max.
  double dist, T0;
  ASSERT_EQ(aerial_lut_texel_to_params(&bu, 0, 0, &dist, &T0), AERIAL_OK);
  EXPECT_NEAR(T0, desc.turbidity_max, 1e-9);
  ASSERT_EQ(aerial_lut_texel_to_params(&desc, 0, 0, &dist, &T0), AERIAL_OK);
  EXPECT_NEAR(T0, desc.turbidity_min, 1e-9);
  std::remove(td_path.c_str());
  std::remove(bu_path.c_str());
}

TEST_F(LutExr, OlderStructSizeAndBadRowOrder) {
  aerial_lut_desc d = desc;
  d.struct_size =
      offsetof(aerial_lut_desc, elevation_max_rad) + sizeof(double);  // before row_order
  d.row_order = 7;  // past the caller's struct: not read
  uint64_t bytes = 0;
  EXPECT_EQ(aerial_lut_size_bytes(&d, &bytes), AERIAL_OK) << aerial_last_error();
  d = desc;
  d.row_order = 2;
  EXPECT_EQ(aerial_lut_size_bytes(&d, &bytes), AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(aerial_last_error()).find("row_order"), std::string::npos);
}

}  // namespace
