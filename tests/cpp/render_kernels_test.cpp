// Every fast kernel (each instruction set compiled in that this CPU runs,
// forced through the test hook) gives the same bits as the scalar reference kernel, on every pixel
// format, transfer, operation and layout: packed and padded strides, in place and out of place,
// with and without a mask, full, scattered, banded and absent geometry, and outputs past the
// streaming-store threshold. Pixels and depths are random, including the edge values the kernels
// branch on (0, −0, +inf, below the skip distance, beyond the table's last knot, saturated bytes).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "core/common/srgb.hpp"
#include "core/render/kernel_dispatch.hpp"
#include "core/render/reference_kernel.hpp"
#include "core/render/render_image.hpp"
#include "core/render/render_plan.hpp"
#include "core/render/srgb_codec.hpp"
#include "tests/cpp/synthetic_atmospheres.hpp"

namespace aerial {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

const RenderAtmosphere& atm_a() { return render_test::thin(); }
const RenderAtmosphere& atm_b() { return render_test::thick(); }

struct Buffer {
  std::vector<float> storage;  // float-aligned
  ImageView view;
  Buffer(int w, int h, PixelFormat f, Transfer t, int pad_px) {
    view.width = w;
    view.height = h;
    view.format = f;
    view.transfer = t;
    view.stride_bytes = static_cast<std::int64_t>(w + pad_px) * bytes_per_pixel(f);
    storage.assign(static_cast<std::size_t>(view.stride_bytes * h / 4 + 1), 0.0f);
    view.data = storage.data();
  }
  unsigned char* bytes() { return reinterpret_cast<unsigned char*>(storage.data()); }
  std::size_t size() const { return storage.size() * sizeof(float); }
};

enum class Geometry { Full, Scattered, Band, None, Far };

struct Case {
  RenderOp op;
  PixelFormat format;
  Transfer transfer;
  int width, height, pad_px;
  bool in_place, mask;
  Geometry geometry;
};

std::string describe(const Case& c, const std::string& isa) {
  const char* ops[] = {"apply", "remove", "transfer"};
  const char* geo[] = {"full", "scattered", "band", "none", "far"};
  return isa + " " + ops[static_cast<int>(c.op)] + " format " +
         std::to_string(static_cast<int>(c.format)) +
         (c.transfer == Transfer::Srgb ? " srgb " : " linear ") + std::to_string(c.width) + "x" +
         std::to_string(c.height) + " pad " + std::to_string(c.pad_px) +
         (c.in_place ? " in-place" : " out-of-place") + (c.mask ? " mask " : " ") +
         geo[static_cast<int>(c.geometry)];
}

// A distance beyond which 1 − Γ ≥ 0.01 in every channel of atm_a: there apply's values
// I·Γ + A·(1 − Γ) stay above the sRGB linear segment (x < 0.0031308) for the tests' airlights.
float far_m() {
  static const float s = [] {
    float d = 1.0f, g[3];
    for (;; d *= 1.05f) {
      atm_a().table.lookup(d, g);
      if (std::max({g[0], g[1], g[2]}) <= 0.99f) return d;
    }
  }();
  return s;
}

// The depth values the kernels branch on, and ordinary ones (log-uniform 1 m – 2e6 m). Far: every
// pixel processed and beyond far_m(), so that the scan marks the rows for the AVX-512 apply's
// path without per-block pass A (Plan::row_fast), except every fourth row, which has one near
// pixel, and every fifth, which has one without geometry.
float random_depth(std::mt19937& rng, Geometry g, int x, int y, int w, int h) {
  if (g == Geometry::None) return (rng() & 1) ? 0.0f : kInf;
  if (g == Geometry::Far) {
    if (y % 4 == 1 && x == (7 * y) % w) return 60.0f;
    if (y % 5 == 2 && x == (3 * y) % w) return 0.0f;
    return std::exp(std::uniform_real_distribution<float>(std::log(far_m()), std::log(2e6f))(rng));
  }
  if (g == Geometry::Band && (y < h / 3 || y >= 2 * h / 3 || x < w / 4)) return 0.0f;
  if (g == Geometry::Scattered && rng() % 10 >= 3) return (rng() & 1) ? 0.0f : kInf;
  switch (rng() % 16) {
    case 0:
      return 0.0f;
    case 1:
      return -0.0f;
    case 2:
      return kInf;
    case 3:
      return static_cast<float>(rng() % 50);  // near: below the skip
    case 4:
      return 1e12f;  // beyond the last knot
    case 5:
      return std::numeric_limits<float>::max();
    default:
      return std::exp(std::uniform_real_distribution<float>(0.0f, 14.5f)(rng));
  }
}

void fill_pixels(std::mt19937& rng, Buffer& b) {
  const ImageView& v = b.view;
  for (int y = 0; y < v.height; ++y) {
    if (is_float(v.format)) {
      float* row = v.row<float>(y);
      const int lanes = v.width * channel_count(v.format);
      for (int i = 0; i < lanes; ++i) {
        const unsigned r = rng() % 16;
        row[i] = r == 0   ? 0.0f
                 : r == 1 ? 1.0f
                 : r == 2 ? 37.5f
                          : std::uniform_real_distribution<float>(0.0f, 2.0f)(rng);
      }
    } else {
      unsigned char* row = v.row<unsigned char>(y);
      const int lanes = v.width * channel_count(v.format);
      for (int i = 0; i < lanes; ++i) {
        const unsigned r = rng() % 16;
        row[i] = static_cast<unsigned char>(r == 0 ? 0 : r == 1 ? 255 : rng() & 0xFF);
      }
    }
  }
}

// Renders the case with the forced kernel set `isa`; returns dst's bytes (all of them, padding
// included, so a write outside the rows' pixels shows too).
std::vector<unsigned char> run(const Case& c, const std::string& isa, unsigned seed) {
  std::mt19937 rng(seed);
  Buffer src(c.width, c.height, c.format, c.transfer, c.pad_px);
  Buffer depth(c.width, c.height, PixelFormat::R32F, Transfer::Linear, c.pad_px);
  Buffer mask(c.width, c.height, PixelFormat::R8, Transfer::Linear, c.pad_px);
  fill_pixels(rng, src);
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) {
      depth.view.row<float>(y)[x] = random_depth(rng, c.geometry, x, y, c.width, c.height);
      mask.view.row<unsigned char>(y)[x] = (rng() % 4 != 0) ? 1 : 0;
    }
  // Padding holds a pattern the kernels must not touch.
  Buffer dst(c.width, c.height, c.format, c.transfer, c.pad_px);
  std::memset(dst.bytes(), 0x5A, dst.size());
  RenderOptions o;
  // Odd seeds: an airlight above 1 in one channel; even: all ≤ 1 (8-bit apply then encodes
  // without an upper clamp, fast_kernels.inc EncodeRange::UpToOne).
  o.airlight_rgb =
      seed % 2 ? std::array<double, 3>{0.8, 0.9, 1.05} : std::array<double, 3>{0.6, 0.75, 1.0};
  o.target_airlight_rgb = {0.7, 0.85, 1.2};
  o.remove_gamma_floor = 0.05;
  o.mask = c.mask ? &mask.view : nullptr;
  render::set_render_kernels_for_testing(isa);
  const ImageView& out = c.in_place ? src.view : dst.view;
  render_aerial_perspective(c.op, atm_a(), c.op == RenderOp::Transfer ? &atm_b() : nullptr,
                            src.view, depth.view, out, o, 1);
  render::set_render_kernels_for_testing("");
  Buffer& result = c.in_place ? src : dst;
  return std::vector<unsigned char>(result.bytes(), result.bytes() + result.size());
}

std::vector<std::string> fast_isas() {
  std::vector<std::string> v = render::available_render_isas();
  v.erase(std::remove(v.begin(), v.end(), "reference"), v.end());
  return v;
}

void expect_same_as_reference(const Case& c, unsigned seed) {
  const std::vector<unsigned char> ref = run(c, "reference", seed);
  for (const std::string& isa : fast_isas()) {
    const std::vector<unsigned char> got = run(c, isa, seed);
    ASSERT_EQ(got.size(), ref.size());
    const auto diff = std::mismatch(got.begin(), got.end(), ref.begin());
    EXPECT_TRUE(diff.first == got.end())
        << describe(c, isa) << ": first differing byte " << (diff.first - got.begin()) << " of "
        << got.size() << " (fast " << int(*diff.first) << ", reference " << int(*diff.second)
        << ")";
  }
}

TEST(RenderKernels, EveryInstructionSetIsOfferedAndForceable) {
  const std::vector<std::string> isas = render::available_render_isas();
  ASSERT_GE(isas.size(), 2u);  // at least the baseline and the reference
  EXPECT_EQ(isas.back(), "reference");
  EXPECT_NE(std::find(isas.begin(), isas.end(), "baseline"), isas.end());
  for (const std::string& isa : isas) {
    render::set_render_kernels_for_testing(isa);
    EXPECT_EQ(
        isa == "reference" ? std::string("reference") : std::string(render::fast_kernels().isa),
        isa);
  }
  render::set_render_kernels_for_testing("");
  // the widest by default, or the one $AERIAL_RENDER_ISA names when it is available here
  const char* forced = std::getenv("AERIAL_RENDER_ISA");
  const bool named = forced && std::find(isas.begin(), isas.end() - 1, forced) != isas.end() - 1;
  EXPECT_EQ(std::string(render::fast_kernels().isa), named ? std::string(forced) : isas.front());
  EXPECT_THROW(render::set_render_kernels_for_testing("avx9000"), Error);
  std::printf("instruction sets here: ");
  for (const std::string& isa : isas) std::printf("%s ", isa.c_str());
  std::printf("\n");
}

TEST(RenderKernels, FastKernelsMatchTheReferenceBitForBit) {
  const PixelFormat formats[] = {PixelFormat::RGB8, PixelFormat::BGR8, PixelFormat::RGBA8,
                                 PixelFormat::RGB32F, PixelFormat::RGBA32F};
  const RenderOp ops[] = {RenderOp::Apply, RenderOp::Remove, RenderOp::Transfer};
  unsigned seed = 1;
  int cases = 0;
  for (RenderOp op : ops)
    for (PixelFormat f : formats)
      for (Transfer t : {Transfer::Linear, Transfer::Srgb}) {
        if (is_float(f) && t == Transfer::Srgb) continue;
        for (Geometry g :
             {Geometry::Full, Geometry::Scattered, Geometry::Band, Geometry::None, Geometry::Far})
          for (int layout = 0; layout < 4; ++layout) {
            // 301 px rows: blocks of 256 plus a tail, and odd 8-pixel remainders.
            Case c{op, f, t, 301, 23, (layout & 1) ? 3 : 0, (layout & 2) != 0, (layout & 1) != 0,
                   g};
            expect_same_as_reference(c, seed++);
            ++cases;
          }
      }
  std::printf("%d cases × %zu fast kernel sets compared with the reference\n", cases,
              fast_isas().size());
}

TEST(RenderKernels, StreamingStoreOutputsMatchTheReference) {
  // Out-of-place outputs of at least kStreamBytes take the streaming-store path: float blocks
  // store directly, 8-bit blocks through L1 scratch (stream_copy).
  const int w8 = 1800, h8 = 1600;
  unsigned seed8 = 300;
  for (PixelFormat f : {PixelFormat::RGB8, PixelFormat::BGR8, PixelFormat::RGBA8}) {
    ASSERT_GE(static_cast<std::int64_t>(w8) * h8 * bytes_per_pixel(f), render::kStreamBytes);
    // RGB8: rows that start off a 64-byte line; the others packed, some pixels left alone
    const bool odd = f == PixelFormat::RGB8;
    expect_same_as_reference(
        Case{RenderOp::Apply, f, Transfer::Srgb, odd ? w8 - 5 : w8, h8, odd ? 3 : 0, false, false,
             odd ? Geometry::Full : Geometry::Scattered},
        seed8++);
  }
  const int w = 1024, h = 1024;
  for (PixelFormat f : {PixelFormat::RGB32F, PixelFormat::RGBA32F}) {
    ASSERT_GE(static_cast<std::int64_t>(w) * h * bytes_per_pixel(f), render::kStreamBytes);
    for (Geometry g : {Geometry::Full, Geometry::Scattered}) {
      expect_same_as_reference(Case{RenderOp::Apply, f, Transfer::Linear, w, h, 0, false, false, g},
                               100 + static_cast<unsigned>(g));
      // an odd padding: rows that do not start 16-byte aligned
      expect_same_as_reference(
          Case{RenderOp::Apply, f, Transfer::Linear, w - 3, h, 1, false, false, g},
          200 + static_cast<unsigned>(g));
    }
  }
}

TEST(RenderKernels, ReferenceIsTheDocumentedUpdate) {
  // The oracle itself, against Eq. 16 written out: I' = I∞ + (I − I∞)·Γ(s) per channel, with
  // Γ from the table (float) and one rounding per float operation.
  const int w = 64, h = 4;
  Buffer src(w, h, PixelFormat::RGB32F, Transfer::Linear, 0);
  Buffer depth(w, h, PixelFormat::R32F, Transfer::Linear, 0);
  Buffer dst(w, h, PixelFormat::RGB32F, Transfer::Linear, 0);
  std::mt19937 rng(7);
  fill_pixels(rng, src);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) depth.view.row<float>(y)[x] = 100.0f * (1 + x + w * y);
  RenderOptions o;
  o.airlight_rgb = {0.8, 0.9, 1.05};
  render::set_render_kernels_for_testing("reference");
  render_aerial_perspective(RenderOp::Apply, atm_a(), nullptr, src.view, depth.view, dst.view, o,
                            1);
  render::set_render_kernels_for_testing("");
  int checked = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float s = depth.view.row<float>(y)[x];
      if (!(s > atm_a().skip_distance_m)) continue;
      float g[3];
      atm_a().table.lookup(s, g);
      for (int c = 0; c < 3; ++c) {
        const double i = src.view.row<float>(y)[3 * x + c], a = o.airlight_rgb[c];
        const double expect = a + (i - a) * g[c];
        // three roundings (a·Γ, I·Γ, the sum) of terms ≤ |I| + a: 4 ulp of that is ample
        EXPECT_NEAR(dst.view.row<float>(y)[3 * x + c], expect, 4 * FLT_EPSILON * (std::fabs(i) + a))
            << x << "," << y << " c" << c;
        ++checked;
      }
    }
  EXPECT_GT(checked, 3 * w * h / 2);
}

// The 8-bit encode of every kernel set as its kernels run it (the AVX-512 one without a table
// read: srgb_codec.hpp, SrgbEncodePoly, with a guard band whose lanes take the table) against the
// reference's table encode on every float that is not clamped — [2^-13, 1), where all 255
// decision thresholds lie — and against the definition, srgb_encode_u8, on a stride through all
// 2^32 bit patterns (negatives, NaN, infinities, subnormals, values above 1). The linear encode
// likewise, and on [2^-13, 1) also against 255·v rounded to nearest.
TEST(RenderKernels, EightBitEncodeMatchesTheReferenceOnEveryFloat) {
  constexpr std::uint32_t kLo = 0x39000000u, kHi = 0x3F800000u;  // 2^-13, 1
  constexpr double kLinearRoundingSlack = 0x1p-16;               // codes
  constexpr std::size_t kChunkFloats = std::size_t{1} << 20;
  std::vector<float> in(kChunkFloats);
  std::vector<std::uint8_t> got(kChunkFloats), want(kChunkFloats);
  const render::KernelSet& ref = render::reference_kernels();
  for (const std::string& isa : fast_isas()) {
    render::set_render_kernels_for_testing(isa);
    const render::KernelSet& k = render::fast_kernels();
    for (Transfer t : {Transfer::Srgb, Transfer::Linear}) {
      std::int64_t mismatches = 0, checked = 0;
      std::uint32_t first_bad = 0;
      for (std::uint64_t b0 = kLo; b0 < kHi; b0 += kChunkFloats) {
        const std::size_t n =
            static_cast<std::size_t>(std::min<std::uint64_t>(kChunkFloats, kHi - b0));
        for (std::size_t i = 0; i < n; ++i) {
          const std::uint32_t bits = static_cast<std::uint32_t>(b0 + i);
          std::memcpy(&in[i], &bits, 4);
        }
        k.encode_u8(in.data(), got.data(), static_cast<std::int64_t>(n), t);
        ref.encode_u8(in.data(), want.data(), static_cast<std::int64_t>(n), t);
        for (std::size_t i = 0; i < n; ++i)
          if (got[i] != want[i] && mismatches++ == 0)
            first_bad = static_cast<std::uint32_t>(b0 + i);
        // The linear encode is also held against what it means, independently of how any set
        // computes it (the reference's own is linear_encode_u8): the nearest code to 255·v, up to
        // the two float roundings of v·255 + 0.5 (each ≤ half an ulp, 2^-17, below 256).
        if (t == Transfer::Linear)
          for (std::size_t i = 0; i < n; ++i)
            if (std::fabs(got[i] - 255.0 * in[i]) > 0.5 + kLinearRoundingSlack && mismatches++ == 0)
              first_bad = static_cast<std::uint32_t>(b0 + i);
        checked += static_cast<std::int64_t>(n);
      }
      // A stride through every bit pattern, against the definition.
      std::size_t n = 0;
      for (std::uint64_t b = 0; b < (std::uint64_t{1} << 32); b += 65521) {
        const std::uint32_t bits = static_cast<std::uint32_t>(b);
        std::memcpy(&in[n++], &bits, 4);
      }
      k.encode_u8(in.data(), got.data(), static_cast<std::int64_t>(n), t);
      for (std::size_t i = 0; i < n; ++i) {
        const float v = in[i];
        const std::uint8_t def = t == Transfer::Srgb ? srgb_encode_u8(v) : linear_encode_u8(v);
        std::uint32_t bits;
        std::memcpy(&bits, &v, 4);
        if (got[i] != def && mismatches++ == 0) first_bad = bits;
      }
      checked += static_cast<std::int64_t>(n);
      EXPECT_EQ(mismatches, 0) << isa << (t == Transfer::Srgb ? " srgb" : " linear")
                               << ": first at float bits 0x" << std::hex << first_bad;
      std::printf("%s %s encode: %lld floats, %lld differ from the reference\n", isa.c_str(),
                  t == Transfer::Srgb ? "srgb" : "linear", static_cast<long long>(checked),
                  static_cast<long long>(mismatches));
    }
  }
  render::set_render_kernels_for_testing("");
}

// Lanes that land on a code boundary: the airlight sits exactly on decision thresholds of the
// sRGB encode and the depths are where Γ ∈ [1e-7, 1e-4], so a pixel's value I·Γ + A·(1 − Γ) is
// within ~1e-5 of the threshold on either side — for many lanes inside the vector encode's guard
// band (srgb_codec.hpp: kSrgbPolyGuard), where they must take the table encode. The output must be
// the reference's; the case must also reach what it is about: lanes inside the band (counted from
// Eq. 16 in double) and both codes of each boundary in the output. Then again with every third
// pixel masked out: blocks where some pixels keep their input, whose undecided lanes the AVX-512
// apply finishes after its loop (fast_kernels.inc, kDeferred) without touching those pixels.
TEST(RenderKernels, LanesOnCodeBoundariesMatchTheReference) {
  const int w = 301, h = 9;
  const int codes[3] = {37, 128, 211};
  float threshold[3];
  for (int c = 0; c < 3; ++c)
    threshold[c] = static_cast<float>(srgb_decode((codes[c] + 0.5) / 255.0));
  // Depths from where some channel's Γ is below 1e-4 to where every channel's is below 1e-7 (or
  // the table ends): each channel has a part of the range where its Γ ∈ [1e-7, 1e-4].
  auto gamma = [](double s, bool largest) {
    float g[3];
    atm_a().table.lookup(static_cast<float>(s), g);
    return largest ? std::max({g[0], g[1], g[2]}) : std::min({g[0], g[1], g[2]});
  };
  double s_lo = 1.0, s_hi;
  while (gamma(s_lo, false) > 1e-4) s_lo *= 1.01;
  s_hi = s_lo;
  while (gamma(s_hi, true) > 1e-7 && s_hi < atm_a().table.distance_hi_m()) s_hi *= 1.01;
  ASSERT_GT(s_hi, 1.2 * s_lo);
  for (bool masked : {false, true})
    for (PixelFormat f : {PixelFormat::RGB8, PixelFormat::BGR8, PixelFormat::RGBA8})
      for (RenderOp op : {RenderOp::Apply, RenderOp::Transfer}) {
        std::vector<std::vector<unsigned char>> outs;
        const std::vector<std::string> isas = render::available_render_isas();  // reference last
        for (const std::string& isa : isas) {
          std::mt19937 rng(11);
          Buffer src(w, h, f, Transfer::Srgb, 0);
          Buffer depth(w, h, PixelFormat::R32F, Transfer::Linear, 0);
          Buffer dst(w, h, f, Transfer::Srgb, 0);
          Buffer mask(w, h, PixelFormat::R8, Transfer::Linear, 0);
          fill_pixels(rng, src);
          for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) mask.view.row<unsigned char>(y)[x] = (x + y) % 3 != 0;
          for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
              depth.view.row<float>(y)[x] = static_cast<float>(
                  s_lo * std::pow(s_hi / s_lo, std::uniform_real_distribution<double>(0, 1)(rng)));
          RenderOptions o;
          o.airlight_rgb = {threshold[0], threshold[1], threshold[2]};
          o.target_airlight_rgb = o.airlight_rgb;
          o.mask = masked ? &mask.view : nullptr;
          render::set_render_kernels_for_testing(isa);
          render_aerial_perspective(op, atm_a(), op == RenderOp::Transfer ? &atm_a() : nullptr,
                                    src.view, depth.view, dst.view, o, 1);
          render::set_render_kernels_for_testing("");
          outs.emplace_back(dst.bytes(), dst.bytes() + dst.size());
          if (isa != "reference" || masked) continue;
          const int ch = channel_count(f);
          for (int c = 0; c < 3; ++c) {
            const int lane = f == PixelFormat::BGR8 ? 2 - c : c;
            int below = 0, above = 0, in_band = 0;
            for (int y = 0; y < h; ++y)
              for (int x = 0; x < w; ++x) {
                const int v = dst.view.row<unsigned char>(y)[ch * x + lane];
                below += v == codes[c];
                above += v == codes[c] + 1;
                float g[3];
                atm_a().table.lookup(depth.view.row<float>(y)[x], g);
                const double i = srgb_decode(src.view.row<unsigned char>(y)[ch * x + lane] / 255.0);
                const double r = threshold[c] + (i - threshold[c]) * g[c];
                const double code = 255.0 * srgb_encode(r);
                in_band += std::fabs(code - (codes[c] + 0.5)) < kSrgbPolyGuard / 65536.0;
              }
            EXPECT_GT(below, 0) << "channel " << c;
            EXPECT_GT(above, 0) << "channel " << c;
            EXPECT_GT(in_band, w * h / 50) << "channel " << c;
            if (f == PixelFormat::RGB8 && op == RenderOp::Apply)
              std::printf("channel %d: %d of %d lanes inside the guard band\n", c, in_band, w * h);
          }
        }
        for (std::size_t i = 0; i + 1 < outs.size(); ++i) {
          const auto diff = std::mismatch(outs[i].begin(), outs[i].end(), outs.back().begin());
          EXPECT_TRUE(diff.first == outs[i].end())
              << isas[i] << (masked ? " masked" : "") << " format " << static_cast<int>(f) << " op "
              << static_cast<int>(op) << ": first differing byte " << (diff.first - outs[i].begin())
              << " (fast " << int(*diff.first) << ", reference " << int(*diff.second) << ")";
        }
      }
}

// ---- which instruction sets were tested -----------------------------------------------------
// The tests above compare every set this CPU runs; a set compiled in that the CPU lacks is not
// compared. One test per compiled set says so: it passes where the set runs, is skipped where the
// CPU lacks it, and fails there instead when $AERIAL_REQUIRE_ISAS (comma-separated, e.g.
// "avx2,avx512"; .ci/test.sh sets it to what the CPU reports) names it.

std::vector<std::string> required_isas() {
  std::vector<std::string> v;
  const char* env = std::getenv("AERIAL_REQUIRE_ISAS");
  std::string s = env ? env : "";
  for (std::size_t start = 0; start <= s.size();) {
    std::size_t end = s.find(',', start);
    if (end == std::string::npos) end = s.size();
    std::string name = s.substr(start, end - start);
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t") + 1);
    if (!name.empty()) v.push_back(name);
    start = end + 1;
  }
  return v;
}

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

TEST(RenderKernels, RequiredInstructionSetsAreCompiledIn) {
  const std::vector<std::string> compiled = render::compiled_render_isas();
  for (const std::string& isa : required_isas())
    EXPECT_TRUE(contains(compiled, isa))
        << "AERIAL_REQUIRE_ISAS names '" << isa << "', which is not a render instruction set "
        << "compiled in here";
  std::printf("AERIAL_REQUIRE_ISAS: %s\n",
              std::getenv("AERIAL_REQUIRE_ISAS") ? std::getenv("AERIAL_REQUIRE_ISAS") : "(unset)");
}

// Remove and transfer amplify by up to 1/floor (and transfer's gain): float pixels near float's
// range must come out finite — as computed where the exact result B + (I − A)·K is a float, as
// FLT_MAX (counted) where it exceeds FLT_MAX — the same bits and the same count on every kernel.
// The depths put most pixels beyond the floor's distance (K = 1/floor = 1e6 at floor 1e-6).
// One float step above the red airlight 2.9e38 of run_overflow: (I − A)·1e6 ≈ 2e37.
float near_airlight() { return std::nextafter(2.9e38f, kInf); }

struct OverflowRun {
  std::vector<float> out, in;
  std::int64_t overflowed = 0;
};

OverflowRun run_overflow(RenderOp op, PixelFormat f, bool in_place, bool mask,
                         const std::string& isa) {
  const int w = 67, h = 5, kc = channel_count(f);
  std::mt19937 rng(4242);
  Buffer src(w, h, f, Transfer::Linear, 1), depth(w, h, PixelFormat::R32F, Transfer::Linear, 1);
  Buffer dst(w, h, f, Transfer::Linear, 1), m(w, h, PixelFormat::R8, Transfer::Linear, 1);
  const float huge[] = {1e34f, 3e38f, FLT_MAX, near_airlight(), 1e28f, 0.5f, -1e34f};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < kc; ++c) src.view.row<float>(y)[kc * x + c] = huge[rng() % 7];
      depth.view.row<float>(y)[x] = rng() % 5 == 0 ? 3000.0f : 1e12f;
      m.view.row<unsigned char>(y)[x] = rng() % 4 != 0;
    }
  OverflowRun r;
  r.in = src.storage;
  RenderOptions o;
  // A near the pixels: I − A small, I·K and A·K both beyond FLT_MAX
  o.airlight_rgb = {2.9e38, 1e-3, 1.0};
  o.target_airlight_rgb = {2.9e38, 1e-3, 3.0};
  o.remove_gamma_floor = 1e-6;
  o.mask = mask ? &m.view : nullptr;
  render::set_render_kernels_for_testing(isa);
  const ImageView& out = in_place ? src.view : dst.view;
  r.overflowed =
      render_aerial_perspective(op, atm_a(), op == RenderOp::Transfer ? &atm_b() : nullptr,
                                src.view, depth.view, out, o, 1)
          .pixels_overflowed;
  render::set_render_kernels_for_testing("");
  r.out = in_place ? src.storage : dst.storage;
  return r;
}

TEST(RenderKernels, HugeFloatsStayFiniteAndAgreeOnEveryKernel) {
  for (RenderOp op : {RenderOp::Remove, RenderOp::Transfer})
    for (PixelFormat f : {PixelFormat::RGB32F, PixelFormat::RGBA32F})
      for (bool in_place : {false, true})
        for (bool mask : {false, true}) {
          const Case c{op, f, Transfer::Linear, 67, 5, 1, in_place, mask, Geometry::Full};
          const OverflowRun ref = run_overflow(op, f, in_place, mask, "reference");
          EXPECT_GT(ref.overflowed, 0) << describe(c, "reference");
          int finite_from_overflow = 0;
          for (std::size_t i = 0; i < ref.out.size(); ++i) {
            EXPECT_TRUE(std::isfinite(ref.out[i])) << describe(c, "reference") << ": lane " << i
                                                   << " = " << ref.out[i] << " from " << ref.in[i];
            // I one step above A = 2.9e38: the float update overflows (I·K, A·K > FLT_MAX), the
            // exact A + (I − A)·K ≈ 3.1e38 is a float and is written
            if (ref.in[i] == near_airlight() && ref.out[i] > 3.0e38f && ref.out[i] < FLT_MAX)
              ++finite_from_overflow;
          }
          if (op == RenderOp::Remove) EXPECT_GT(finite_from_overflow, 0) << describe(c, "");
          for (const std::string& isa : fast_isas()) {
            const OverflowRun got = run_overflow(op, f, in_place, mask, isa);
            EXPECT_EQ(got.overflowed, ref.overflowed) << describe(c, isa);
            EXPECT_EQ(0, std::memcmp(got.out.data(), ref.out.data(), ref.out.size() * 4))
                << describe(c, isa);
          }
        }
}

class RenderInstructionSet : public ::testing::TestWithParam<std::string> {};

TEST_P(RenderInstructionSet, IsComparedWithTheReference) {
  const std::string isa = GetParam();
  if (!contains(fast_isas(), isa)) {
    if (contains(required_isas(), isa))
      FAIL() << isa << " is named in AERIAL_REQUIRE_ISAS but this CPU cannot run it: its kernels "
             << "were not tested";
    GTEST_SKIP() << isa << " is compiled in but this CPU cannot run it: not tested here";
  }
  render::set_render_kernels_for_testing(isa);
  EXPECT_EQ(std::string(render::fast_kernels().isa), isa);
  render::set_render_kernels_for_testing("");
  // one case of each operation, 8-bit sRGB and float, through this set and the reference
  unsigned seed = 9000;
  for (RenderOp op : {RenderOp::Apply, RenderOp::Remove, RenderOp::Transfer})
    for (PixelFormat f : {PixelFormat::RGB8, PixelFormat::RGBA32F}) {
      const Case c{op,    f,    is_float(f) ? Transfer::Linear : Transfer::Srgb,
                   301,   23,   3,
                   false, true, Geometry::Scattered};
      const std::vector<unsigned char> ref = run(c, "reference", seed);
      EXPECT_TRUE(run(c, isa, seed++) == ref) << describe(c, isa);
    }
  std::printf("tested: %s\n", isa.c_str());
}

INSTANTIATE_TEST_SUITE_P(RenderKernels, RenderInstructionSet,
                         ::testing::ValuesIn(render::compiled_render_isas()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace aerial
