// CPU rendering (Eq. 16, its inverse, Eq. 18) over images with depth: limits, inverses, format
// agreement, untouched pixels, skipping, threads, bad input and memory bounds.
#include "core/render/render_image.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <thread>
#include <vector>

#include "core/common/error.hpp"
#include "core/common/srgb.hpp"
#include "core/context/aerial_perspective.hpp"
#include "core/render/attenuation.hpp"
#include "tests/cpp/synthetic_atmospheres.hpp"

namespace aerial {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

using render_test::synthetic;
using render_test::synthetic_thick;
using render_test::thick;
using render_test::thin;

// An owned image with a margin of guard bytes around a view of odd stride.
struct Image {
  std::vector<unsigned char> bytes;
  ImageView view;
  std::int64_t offset = 0;
  Image(int w, int h, PixelFormat f, Transfer t = Transfer::Linear, int pad_bytes = 0,
        int guard = 64) {
    view.width = w;
    view.height = h;
    view.format = f;
    view.transfer = t;
    view.stride_bytes = static_cast<std::int64_t>(w) * bytes_per_pixel(f) + pad_bytes;
    bytes.assign(view.stride_bytes * h + 2 * guard, 0xA5);
    offset = guard;
    view.data = bytes.data() + offset;
    for (int y = 0; y < h; ++y)
      std::memset(view.row<unsigned char>(y), 0, static_cast<std::size_t>(w) * bytes_per_pixel(f));
  }
  template <typename T>
  T& at(int x, int y, int c = 0) {
    return view.row<T>(y)[x * channel_count(view.format) + c];
  }
  // Guard bytes and row padding still hold 0xA5.
  bool guards_intact() const {
    const std::int64_t row = static_cast<std::int64_t>(view.width) * bytes_per_pixel(view.format);
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(bytes.size()); ++i) {
      const std::int64_t k = i - offset;
      const bool inside =
          k >= 0 && k < view.stride_bytes * view.height && (k % view.stride_bytes) < row;
      if (!inside && bytes[i] != 0xA5) return false;
    }
    return true;
  }
};

Image random_float(int w, int h, PixelFormat f, unsigned seed, int pad = 0) {
  Image im(w, h, f, Transfer::Linear, pad);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w * channel_count(f); ++x) im.view.row<float>(y)[x] = u(rng);
  return im;
}

Image random_u8(int w, int h, PixelFormat f, unsigned seed, int pad = 0) {
  Image im(w, h, f, Transfer::Srgb, pad);
  std::mt19937 rng(seed);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w * channel_count(f); ++x)
      im.view.row<std::uint8_t>(y)[x] = static_cast<std::uint8_t>(rng() & 255);
  return im;
}

// Depth with log-uniform distances in [lo, hi] and some no-geometry pixels (0, +inf).
Image depth_map(int w, int h, unsigned seed, double lo = 10.0, double hi = 1e5, int pad = 0) {
  Image d(w, h, PixelFormat::R32F, Transfer::Linear, pad);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const unsigned r = rng() % 10;
      d.at<float>(x, y) = r == 0 ? 0.0f : r == 1 ? kInf : static_cast<float>(std::exp(u(rng)));
    }
  return d;
}

Image constant_depth(int w, int h, float s) {
  Image d(w, h, PixelFormat::R32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) d.at<float>(x, y) = s;
  return d;
}

RenderOptions airlight(double r, double g, double b) {
  RenderOptions o;
  o.airlight_rgb = {r, g, b};
  return o;
}

RenderReport apply(const RenderAtmosphere& a, const ImageView& src, const ImageView& depth,
                   const ImageView& dst, const RenderOptions& o, int threads = 1) {
  return render_aerial_perspective(RenderOp::Apply, a, nullptr, src, depth, dst, o, threads);
}

// ---- Eq. 16 limits ------------------------------------------------------------------------------

TEST(Apply, NearIsTheObjectFarIsTheAirlight) {
  const RenderOptions o = airlight(0.9, 0.6, 0.3);
  for (bool exact : {false, true}) {
    RenderOptions oe = o;
    oe.exact = exact;
    Image src = random_float(8, 2, PixelFormat::RGB32F, 1);
    Image dst(8, 2, PixelFormat::RGB32F);
    Image depth(8, 2, PixelFormat::R32F);
    for (int x = 0; x < 8; ++x) depth.at<float>(x, 0) = 1e-3f, depth.at<float>(x, 1) = 1e9f;
    apply(thin(), src.view, depth.view, dst.view, oe);
    for (int x = 0; x < 8; ++x)
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(dst.at<float>(x, 0, c), src.at<float>(x, 0, c));  // skipped: exactly the object
        EXPECT_NEAR(dst.at<float>(x, 1, c), o.airlight_rgb[c], 1e-6);
      }
  }
}

// Eq. 16 against the exact Γ at every pixel, table and exact paths: within 1/1024.
TEST(Apply, MatchesEq16WithExactGamma) {
  const RenderOptions base = airlight(0.8, 0.7, 0.95);
  Image src = random_float(97, 31, PixelFormat::RGBA32F, 2);
  Image depth = depth_map(97, 31, 3, 1.0, 2e5);
  for (bool exact : {false, true}) {
    RenderOptions o = base;
    o.exact = exact;
    Image dst(97, 31, PixelFormat::RGBA32F);
    apply(thin(), src.view, depth.view, dst.view, o, 2);
    double worst = 0, worst_skip = 0;
    for (int y = 0; y < 31; ++y)
      for (int x = 0; x < 97; ++x) {
        const float s = depth.at<float>(x, y);
        const bool geometry = s > 0 && s < kInf;
        const auto g = synthetic(s);
        for (int c = 0; c < 3; ++c) {
          const double i0 = src.at<float>(x, y, c);
          const double eq16 = i0 * g[c] + o.airlight_rgb[c] * (1 - g[c]);
          const bool processed = geometry && s > thin().skip_distance_m;
          const double want = processed ? eq16 : i0;
          worst = std::max(worst, std::fabs(dst.at<float>(x, y, c) - want));
          // Skipped near pixels: the haze they miss is < 1/2048 of |I0 − I∞|.
          if (geometry) worst_skip = std::max(worst_skip, std::fabs(dst.at<float>(x, y, c) - eq16));
        }
        EXPECT_EQ(dst.at<float>(x, y, 3), src.at<float>(x, y, 3));  // alpha
      }
    EXPECT_LT(worst_skip, 1.0 / 1024) << "exact = " << exact;
    EXPECT_LT(worst_skip, 1.0 / 2048 + 2e-5) << "exact = " << exact;
    // Tighter: the table's design bound (1.8e-5) times |I0 − I∞| ≤ 1, and float rounding.
    EXPECT_LT(worst, exact ? 1e-6 : 2e-5) << "exact = " << exact;
  }
}

// ---- inverse and Eq. 18
// ---------------------------------------------------------------------------

// remove(apply(x)) = x where Γ ≥ 0.05 (both use the same Γ, so only rounding is left: the division
// by Γ ≥ 0.05 amplifies float rounding of ~1e-7 by ≤ 20).
TEST(Remove, UndoesApplyWhereGammaAboveFloor) {
  const RenderOptions o = airlight(0.85, 0.8, 0.9);
  Image src = random_float(64, 16, PixelFormat::RGB32F, 4);
  Image depth = depth_map(64, 16, 5, 10.0, 3e4);  // Γ ≥ 0.05 for all channels up to ~5e3 m
  Image hazy(64, 16, PixelFormat::RGB32F), back(64, 16, PixelFormat::RGB32F);
  apply(thick(), src.view, depth.view, hazy.view, o);
  const RenderReport r = render_aerial_perspective(RenderOp::Remove, thick(), nullptr, hazy.view,
                                                   depth.view, back.view, o, 1);
  int compared = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 64; ++x) {
      const auto g = synthetic_thick(depth.at<float>(x, y));
      if (std::min({g[0], g[1], g[2]}) < 0.05) continue;
      ++compared;
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(back.at<float>(x, y, c), src.at<float>(x, y, c), 1e-5);
    }
  EXPECT_GT(compared, 200);
  EXPECT_GT(r.pixels_below_floor, 0);  // the far pixels were clamped, and counted
}

TEST(Remove, FloorBoundsTheResultAndCanFail) {
  RenderOptions o = airlight(1, 1, 1);
  Image src = random_float(16, 4, PixelFormat::RGB32F, 6);
  Image depth = constant_depth(16, 4, 1e5f);  // Γ ≈ e^−30: far below the floor
  Image dst(16, 4, PixelFormat::RGB32F);
  const RenderReport r = render_aerial_perspective(RenderOp::Remove, thick(), nullptr, src.view,
                                                   depth.view, dst.view, o, 1);
  EXPECT_EQ(r.pixels_below_floor, 64);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 16; ++x)
      for (int c = 0; c < 3; ++c) {
        const float v = dst.at<float>(x, y, c);
        EXPECT_TRUE(std::isfinite(v));
        EXPECT_GE(v, 0.0f);  // (I − 1)/0.05 + 1 clamped at 0
        EXPECT_LE(v, 1.0f);
      }
  o.fail_below_floor = true;
  Image untouched(16, 4, PixelFormat::RGB32F);
  try {
    render_aerial_perspective(RenderOp::Remove, thick(), nullptr, src.view, depth.view,
                              untouched.view, o, 1);
    FAIL() << "expected OutOfDomain";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::OutOfDomain);
    EXPECT_NE(std::string(e.what()).find("remove_gamma_floor"), std::string::npos) << e.what();
  }
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 16 * 3; ++x) EXPECT_EQ(untouched.view.row<float>(y)[x], 0.0f);
}

TEST(Transfer, EqualAtmospheresAreTheIdentity) {
  RenderOptions o = airlight(0.7, 0.8, 0.9);
  o.target_airlight_rgb = o.airlight_rgb;
  Image src = random_float(40, 8, PixelFormat::RGB32F, 7);
  Image depth = depth_map(40, 8, 8, 10.0, 1e4);
  Image dst(40, 8, PixelFormat::RGB32F);
  render_aerial_perspective(RenderOp::Transfer, thick(), &thick(), src.view, depth.view, dst.view,
                            o, 1);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 120; ++x)
      EXPECT_NEAR(dst.view.row<float>(y)[x], src.view.row<float>(y)[x], 1e-6);  // float rounding
  Image src8 = random_u8(40, 8, PixelFormat::RGB8, 9),
        dst8(40, 8, PixelFormat::RGB8, Transfer::Srgb);
  render_aerial_perspective(RenderOp::Transfer, thick(), &thick(), src8.view, depth.view, dst8.view,
                            o, 1);
  for (int y = 0; y < 8; ++y)
    EXPECT_EQ(std::memcmp(dst8.view.row<char>(y), src8.view.row<char>(y), 120), 0);
}

// Eq. 18 as printed, term by term, against the kernel.
TEST(Transfer, MatchesEq18) {
  RenderOptions o = airlight(0.7, 0.75, 0.8);
  o.target_airlight_rgb = {0.9, 0.85, 0.95};
  Image src = random_float(50, 6, PixelFormat::RGB32F, 10);
  Image depth = depth_map(50, 6, 11, 10.0, 2e3);
  Image dst(50, 6, PixelFormat::RGB32F);
  const RenderReport r = render_aerial_perspective(RenderOp::Transfer, thin(), &thick(), src.view,
                                                   depth.view, dst.view, o, 1);
  EXPECT_EQ(r.skip_distance_m, 0.0);  // different airlights: even near pixels are rescaled
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 50; ++x) {
      const float s = depth.at<float>(x, y);
      const auto g1 = synthetic(s), g2 = synthetic_thick(s);
      for (int c = 0; c < 3; ++c) {
        const double i1 = src.at<float>(x, y, c);
        const double a1 = o.airlight_rgb[c], a2 = o.target_airlight_rgb[c];
        const double want =
            (s > 0 && s < kInf) ? i1 * a2 * g2[c] / (a1 * g1[c]) + a2 * (1 - g2[c] / g1[c]) : i1;
        EXPECT_NEAR(dst.at<float>(x, y, c), std::max(want, 0.0), 2e-4) << x << "," << y;
      }
    }
}

// ---- formats
// --------------------------------------------------------------------------------------

// The 8-bit path (decode, compute, exact re-encode) and the float path on the decoded image agree
// to one code: the only difference is the final rounding of the float result.
TEST(Formats, EightBitAndFloatAgree) {
  const RenderOptions o = airlight(0.9, 0.8, 0.7);
  const int w = 73, h = 19;
  Image src8 = random_u8(w, h, PixelFormat::RGBA8, 12, 3);
  Image srcf(w, h, PixelFormat::RGBA32F);
  const auto& dec = srgb_decode_table();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w * 4; ++x)
      srcf.view.row<float>(y)[x] = dec[src8.view.row<std::uint8_t>(y)[x]];
  Image depth = depth_map(w, h, 13, 10.0, 1e5, 8);
  for (RenderOp op : {RenderOp::Apply, RenderOp::Remove, RenderOp::Transfer}) {
    RenderOptions oo = o;
    oo.target_airlight_rgb = {0.6, 0.7, 0.8};
    Image dst8(w, h, PixelFormat::RGBA8, Transfer::Srgb, 5), dstf(w, h, PixelFormat::RGBA32F);
    render_aerial_perspective(op, thin(), &thick(), src8.view, depth.view, dst8.view, oo, 1);
    render_aerial_perspective(op, thin(), &thick(), srcf.view, depth.view, dstf.view, oo, 1);
    int worst = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        for (int c = 0; c < 3; ++c) {
          const int f = srgb_encode_u8(dstf.at<float>(x, y, c));
          worst = std::max(worst, std::abs(f - dst8.at<std::uint8_t>(x, y, c)));
        }
        EXPECT_EQ(dst8.at<std::uint8_t>(x, y, 3), src8.at<std::uint8_t>(x, y, 3));
      }
    EXPECT_LE(worst, 1) << "op " << static_cast<int>(op);
    EXPECT_TRUE(dst8.guards_intact());
  }
}

TEST(Formats, BgrIsRgbSwapped) {
  const RenderOptions o = airlight(0.95, 0.5, 0.2);  // distinct channels expose a swap
  Image rgb = random_u8(30, 5, PixelFormat::RGB8, 14);
  Image bgr(30, 5, PixelFormat::BGR8, Transfer::Srgb);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 30; ++x)
      for (int c = 0; c < 3; ++c) bgr.at<std::uint8_t>(x, y, 2 - c) = rgb.at<std::uint8_t>(x, y, c);
  Image depth = depth_map(30, 5, 15);
  Image out_rgb(30, 5, PixelFormat::RGB8, Transfer::Srgb),
      out_bgr(30, 5, PixelFormat::BGR8, Transfer::Srgb);
  apply(thin(), rgb.view, depth.view, out_rgb.view, o);
  apply(thin(), bgr.view, depth.view, out_bgr.view, o);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 30; ++x)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(out_bgr.at<std::uint8_t>(x, y, 2 - c), out_rgb.at<std::uint8_t>(x, y, c));
}

TEST(Formats, LinearEightBit) {
  const RenderOptions o = airlight(1, 1, 1);
  Image src(4, 1, PixelFormat::RGB8, Transfer::Linear),
      dst(4, 1, PixelFormat::RGB8, Transfer::Linear);
  for (int x = 0; x < 12; ++x) src.view.row<std::uint8_t>(0)[x] = 0;
  Image depth = constant_depth(4, 1, 1e9f);
  apply(thin(), src.view, depth.view, dst.view, o);
  for (int x = 0; x < 12; ++x) EXPECT_EQ(dst.view.row<std::uint8_t>(0)[x], 255);
}

// ---- untouched pixels, skipping, masks ----------------------------------------------------------

TEST(Untouched, NoGeometryPixelsAreBitIdentical) {
  const RenderOptions o = airlight(0.5, 0.5, 0.5);
  Image src = random_float(33, 9, PixelFormat::RGBA32F, 16, 4);
  // Payloads a computation would change: NaN, −0, denormals, huge values.
  src.at<float>(0, 0, 0) = kNaN;
  src.at<float>(1, 0, 1) = -0.0f;
  src.at<float>(2, 0, 2) = 1e-42f;
  src.at<float>(3, 0, 3) = 3e38f;
  Image depth = depth_map(33, 9, 17, 10.0, 1e5);
  for (int x = 0; x < 4; ++x) depth.at<float>(x, 0) = x % 2 ? kInf : 0.0f;
  Image copy = src;
  copy.view.data = copy.bytes.data() + copy.offset;
  for (bool in_place : {false, true}) {
    Image dst(33, 9, PixelFormat::RGBA32F, Transfer::Linear, 12);
    Image& out = in_place ? copy : dst;
    apply(thin(), in_place ? copy.view : src.view, depth.view, out.view, o, 2);
    for (int y = 0; y < 9; ++y)
      for (int x = 0; x < 33; ++x) {
        const float s = depth.at<float>(x, y);
        const bool untouched = !(s > thin().skip_distance_m && s < kInf);
        for (int c = 0; c < 4; ++c)
          if (untouched || c == 3)
            EXPECT_EQ(std::memcmp(&out.at<float>(x, y, c), &src.at<float>(x, y, c), 4), 0)
                << x << "," << y << "," << c;
      }
    EXPECT_TRUE(out.guards_intact());
  }
}

TEST(Skipping, ReportAndBoundingBox) {
  const RenderOptions o = airlight(1, 1, 1);
  const int w = 200, h = 100;
  Image src = random_float(w, h, PixelFormat::RGB32F, 18);
  Image depth(w, h, PixelFormat::R32F);  // all zero: no geometry …
  for (int y = 40; y < 60; ++y)          // … but a 50×20 block at 5 km
    for (int x = 100; x < 150; ++x) depth.at<float>(x, y) = 5000.0f;
  depth.at<float>(10, 10) = static_cast<float>(thin().skip_distance_m * 0.5);  // near: skipped
  Image dst(w, h, PixelFormat::RGB32F);
  const RenderReport r = apply(thin(), src.view, depth.view, dst.view, o, 3);
  EXPECT_EQ(r.pixels_processed, 50 * 20);
  EXPECT_EQ(r.pixels_skipped, w * h - 50 * 20);
  EXPECT_GT(r.skip_distance_m, 1.0);
  EXPECT_NEAR(r.skip_distance_m, thin().skip_distance_m, 0.0);
  // Outside the box the copy is exact, inside it changed.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool in = x >= 100 && x < 150 && y >= 40 && y < 60;
      const bool same = std::memcmp(&dst.at<float>(x, y), &src.at<float>(x, y), 12) == 0;
      EXPECT_EQ(same, !in) << x << "," << y;
    }
}

TEST(Skipping, MaskLeavesPixelsAlone) {
  RenderOptions o = airlight(1, 1, 1);
  Image src = random_u8(20, 6, PixelFormat::RGB8, 19);
  Image depth = constant_depth(20, 6, 1e5f);
  Image mask(20, 6, PixelFormat::R8, Transfer::Linear, 3);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 20; ++x) mask.at<std::uint8_t>(x, y) = (x + y) % 3 == 0 ? 0 : 200;
  o.mask = &mask.view;
  Image dst(20, 6, PixelFormat::RGB8, Transfer::Srgb);
  const RenderReport r = apply(thin(), src.view, depth.view, dst.view, o);
  int masked = 0;
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 20; ++x) {
      const bool off = mask.at<std::uint8_t>(x, y) == 0;
      masked += off;
      for (int c = 0; c < 3; ++c)
        if (off)
          EXPECT_EQ(dst.at<std::uint8_t>(x, y, c), src.at<std::uint8_t>(x, y, c));
        else
          EXPECT_GE(dst.at<std::uint8_t>(x, y, c), 250);  // Γ(100 km) ≈ e^−2..e^−7
    }
  EXPECT_EQ(r.pixels_skipped, masked);
}

TEST(Threads, ResultIndependentOfThreadCount) {
  const RenderOptions o = airlight(0.9, 0.9, 0.9);
  Image src = random_u8(61, 47, PixelFormat::RGB8, 20, 1);
  Image depth = depth_map(61, 47, 21);
  Image one(61, 47, PixelFormat::RGB8, Transfer::Srgb);
  const RenderReport r1 = apply(thin(), src.view, depth.view, one.view, o, 1);
  for (int threads : {2, 3, 8, 64}) {
    Image many(61, 47, PixelFormat::RGB8, Transfer::Srgb);
    const RenderReport rn = apply(thin(), src.view, depth.view, many.view, o, threads);
    EXPECT_EQ(rn.pixels_processed, r1.pixels_processed);
    for (int y = 0; y < 47; ++y)
      EXPECT_EQ(std::memcmp(one.view.row<char>(y), many.view.row<char>(y), 61 * 3), 0) << threads;
  }
}

// ---- airlight ring ----------------------------------------------------------------------------

TEST(Ring, ConstantRingIsTheScalarAirlightAndSectorsInterpolate) {
  const int w = 16, h = 2;
  Image src = random_float(w, h, PixelFormat::RGB32F, 22);
  Image depth = constant_depth(w, h, 1e9f);  // Γ ≈ 0: the output is the airlight itself
  Image az(w, h, PixelFormat::R32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      az.at<float>(x, y) = static_cast<float>(x * 0.5 - 3.0);   // any value
  const float ring2[6] = {0.2f, 0.4f, 0.6f, 0.8f, 0.6f, 0.4f};  // sectors at 0 and π
  RenderOptions o;
  o.airlight_ring_rgb = ring2;
  o.airlight_ring_count = 2;
  o.view_azimuth = &az.view;
  Image dst(w, h, PixelFormat::RGB32F);
  apply(thin(), src.view, depth.view, dst.view, o);
  for (int x = 0; x < w; ++x) {
    const double phi = az.at<float>(x, 0);
    const double t = std::fmod(std::fmod(phi / M_PI, 2.0) + 2.0, 2.0);  // sector coordinate
    const double f = t < 1 ? t : 2 - t;                                 // weight of sector 1
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(dst.at<float>(x, 0, c), ring2[c] * (1 - f) + ring2[3 + c] * f, 1e-5) << x;
  }
  az.at<float>(5, 1) = kNaN;
  EXPECT_THROW(apply(thin(), src.view, depth.view, dst.view, o), Error);
}

// ---- physical atmospheres through the context -----------------------------------------------

TEST(Context, ApplyThroughCacheMatchesAttenuationModel) {
  const Context ctx(5.0, 2);
  Atmosphere a;
  a.turbidity = 4.36;
  RenderOptions o = airlight(0.8, 0.85, 0.9);
  Image src = random_float(64, 8, PixelFormat::RGB32F, 23);
  Image depth = depth_map(64, 8, 24, 50.0, 6e4);
  Image dst(64, 8, PixelFormat::RGB32F);
  const RenderReport r = apply_aerial_perspective(ctx, a, src.view, depth.view, dst.view, o);
  const AttenuationModel model(ctx.response(), a);
  EXPECT_NEAR(r.skip_distance_m, model.distance_where_haze_reaches(1.0 / 2048), 1.0);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 64; ++x) {
      const float s = depth.at<float>(x, y);
      if (!(s > r.skip_distance_m && s < kInf)) continue;
      const auto g = model.gamma(s);
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(dst.at<float>(x, y, c),
                    src.at<float>(x, y, c) * g[c] + o.airlight_rgb[c] * (1 - g[c]), 1.0 / 1024);
    }
  EXPECT_EQ(ctx.render_cache().builds(), 1u);
  apply_aerial_perspective(ctx, a, src.view, depth.view, dst.view, o);
  EXPECT_EQ(ctx.render_cache().builds(), 1u);  // reused
}

// Concurrent calls on one context (read-only during computation): same results as serial ones.
TEST(Context, ConcurrentCallsOnOneContext) {
  const Context ctx(5.0, 2);
  Image src = random_u8(80, 24, PixelFormat::RGB8, 30);
  Image depth = depth_map(80, 24, 31);
  RenderOptions o = airlight(0.8, 0.8, 0.85);
  std::vector<Image> serial, parallel;
  for (int i = 0; i < 6; ++i) {
    serial.emplace_back(80, 24, PixelFormat::RGB8, Transfer::Srgb);
    parallel.emplace_back(80, 24, PixelFormat::RGB8, Transfer::Srgb);
  }
  auto atmosphere = [](int i) {
    Atmosphere a;
    a.turbidity = 2.0 + (i % 3);  // three atmospheres, each built once by whichever thread is first
    return a;
  };
  for (int i = 0; i < 6; ++i)
    apply_aerial_perspective(ctx, atmosphere(i), src.view, depth.view, serial[i].view, o);
  ctx.render_cache().clear();
  std::vector<std::thread> threads;
  for (int i = 0; i < 6; ++i)
    threads.emplace_back([&, i] {
      apply_aerial_perspective(ctx, atmosphere(i), src.view, depth.view, parallel[i].view, o);
    });
  for (auto& t : threads) t.join();
  for (int i = 0; i < 6; ++i) EXPECT_EQ(serial[i].bytes, parallel[i].bytes) << i;
}

// ---- bad input
// ------------------------------------------------------------------------------------

ErrorKind kind_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.kind();
  }
  ADD_FAILURE() << "no error";
  return ErrorKind::Io;
}

TEST(BadInput, StatusesAndNothingWritten) {
  const RenderOptions o = airlight(1, 1, 1);
  Image src = random_float(8, 4, PixelFormat::RGB32F, 25);
  Image depth = constant_depth(8, 4, 1000.0f);
  Image dst(8, 4, PixelFormat::RGB32F);
  auto run = [&](const ImageView& s, const ImageView& d, const ImageView& t,
                 RenderOptions oo = {}) { apply(thin(), s, d, t, oo); };
  auto untouched = [&] {
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 24; ++x)
        if (dst.view.row<float>(y)[x] != 0.0f) return false;
    return dst.guards_intact();
  };
  // NaN and negative depth, found anywhere, before anything is written.
  for (float bad : {kNaN, -1.0f, -kInf}) {
    Image d = constant_depth(8, 4, 1000.0f);
    d.at<float>(7, 3) = bad;
    EXPECT_EQ(kind_of([&] { run(src.view, d.view, dst.view, o); }), ErrorKind::InvalidArgument);
    EXPECT_TRUE(untouched());
  }
  try {
    Image d = constant_depth(8, 4, 1000.0f);
    d.at<float>(3, 2) = -5.0f;
    run(src.view, d.view, dst.view, o);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("depth(3, 2) = -5"), std::string::npos) << e.what();
  }
  Image small_depth = constant_depth(8, 3, 1000.0f);
  EXPECT_EQ(kind_of([&] { run(src.view, small_depth.view, dst.view, o); }),
            ErrorKind::InvalidArgument);
  Image r32 = constant_depth(8, 4, 1.0f);
  EXPECT_EQ(kind_of([&] { run(r32.view, depth.view, r32.view, o); }), ErrorKind::Unsupported);
  ImageView null_src = src.view;
  null_src.data = nullptr;
  EXPECT_EQ(kind_of([&] { run(null_src, depth.view, dst.view, o); }), ErrorKind::InvalidArgument);
  ImageView short_stride = src.view;
  short_stride.stride_bytes = 8 * 12 - 1;
  EXPECT_EQ(kind_of([&] { run(short_stride, depth.view, dst.view, o); }),
            ErrorKind::InvalidArgument);
  Image dst4(8, 4, PixelFormat::RGBA32F);
  EXPECT_EQ(kind_of([&] { run(src.view, depth.view, dst4.view, o); }), ErrorKind::InvalidArgument);
  Image dst_big(9, 4, PixelFormat::RGB32F);
  EXPECT_EQ(kind_of([&] { run(src.view, depth.view, dst_big.view, o); }),
            ErrorKind::InvalidArgument);
  ImageView shifted = src.view;  // partial overlap of src and dst
  shifted.data = static_cast<unsigned char*>(src.view.data) + 12;
  shifted.width = 7;
  ImageView src7 = src.view;
  src7.width = 7;
  Image depth7 = constant_depth(7, 4, 1000.0f);
  EXPECT_EQ(kind_of([&] { run(src7, depth7.view, shifted, o); }), ErrorKind::InvalidArgument);
  RenderOptions nan_air = o;
  nan_air.airlight_rgb[1] = std::nan("");
  EXPECT_EQ(kind_of([&] { run(src.view, depth.view, dst.view, nan_air); }),
            ErrorKind::InvalidArgument);
  Image srgb_float(8, 4, PixelFormat::RGB32F, Transfer::Srgb);
  EXPECT_EQ(kind_of([&] { run(srgb_float.view, depth.view, srgb_float.view, o); }),
            ErrorKind::Unsupported);
  RenderOptions bad_floor = o;
  bad_floor.remove_gamma_floor = 0.0;
  EXPECT_EQ(kind_of([&] {
              render_aerial_perspective(RenderOp::Remove, thin(), nullptr, src.view, depth.view,
                                        dst.view, bad_floor, 1);
            }),
            ErrorKind::InvalidArgument);
  RenderOptions zero_air = o;
  zero_air.airlight_rgb = {0, 1, 1};
  EXPECT_EQ(kind_of([&] {
              render_aerial_perspective(RenderOp::Transfer, thin(), &thin(), src.view, depth.view,
                                        dst.view, zero_air, 1);
            }),
            ErrorKind::InvalidArgument);
  ImageView odd_stride = src.view;  // float rows must stay 4-byte aligned
  odd_stride.stride_bytes = 8 * 12 + 2;
  odd_stride.height = 3;
  Image depth3 = constant_depth(8, 3, 1000.0f);
  Image dst3(8, 3, PixelFormat::RGB32F);
  EXPECT_EQ(kind_of([&] { run(odd_stride, depth3.view, dst3.view, o); }),
            ErrorKind::InvalidArgument);
  ImageView odd_depth = depth.view;
  odd_depth.data = static_cast<unsigned char*>(depth.view.data) + 1;
  odd_depth.width = 7;
  ImageView src7b = src.view, dst7b = dst.view;
  src7b.width = dst7b.width = 7;
  EXPECT_EQ(kind_of([&] { run(src7b, odd_depth, dst7b, o); }), ErrorKind::InvalidArgument);
  Image mask(8, 4, PixelFormat::R32F);
  RenderOptions bad_mask = o;
  bad_mask.mask = &mask.view;
  EXPECT_EQ(kind_of([&] { run(src.view, depth.view, dst.view, bad_mask); }),
            ErrorKind::InvalidArgument);
  EXPECT_TRUE(untouched());
}

// Sub-views of a larger image with odd strides, every format, in place and not, several thread
// counts: nothing outside the views changes (the guard check; run under ASan by the sanitizer CI).
TEST(Bounds, SubViewsWithOddStrides) {
  const RenderOptions o = airlight(0.9, 0.8, 0.7);
  for (PixelFormat f : {PixelFormat::RGB8, PixelFormat::RGBA8, PixelFormat::BGR8,
                        PixelFormat::RGB32F, PixelFormat::RGBA32F}) {
    for (int w : {1, 3, 257, 300}) {
      const int h = 5;
      // Strides: odd for 8-bit; float views need 4-byte alignment, so 4·odd padding there.
      Image big =
          is_float(f) ? random_float(w + 6, h + 4, f, 26, 12) : random_u8(w + 6, h + 4, f, 26, 5);
      ImageView sub = big.view;  // interior (3, 2) … (3 + w, 2 + h)
      sub.data = big.view.row<unsigned char>(2) + 3 * bytes_per_pixel(f);
      sub.width = w;
      sub.height = h;
      Image depth = depth_map(w, h, 27, 1.0, 1e6, 28);
      Image dst(w, h, f, sub.transfer, is_float(f) ? 20 : 13);
      for (RenderOp op : {RenderOp::Apply, RenderOp::Remove, RenderOp::Transfer}) {
        RenderOptions oo = o;
        oo.target_airlight_rgb = {0.5, 0.6, 0.7};
        render_aerial_perspective(op, thin(), &thick(), sub, depth.view, dst.view, oo, 3);
        EXPECT_TRUE(dst.guards_intact());
      }
      std::vector<unsigned char> before = big.bytes;
      apply(thin(), sub, depth.view, sub, o, 2);  // in place
      for (int y = 0; y < h + 4; ++y)
        for (int x = 0; x < (w + 6) * bytes_per_pixel(f); ++x) {
          const bool inside = y >= 2 && y < 2 + h && x >= 3 * bytes_per_pixel(f) &&
                              x < (3 + w) * bytes_per_pixel(f);
          const std::int64_t i = big.offset + y * big.view.stride_bytes + x;
          if (!inside) ASSERT_EQ(big.bytes[i], before[i]) << x << "," << y;
        }
      EXPECT_TRUE(big.guards_intact());
    }
  }
}

}  // namespace
}  // namespace aerial
