// Issue 9 deliverable 3: every fast kernel (each instruction set compiled in that this CPU runs,
// forced through the test hook) gives the same bits as the scalar reference kernel, on every pixel
// format, transfer, operation and layout: packed and padded strides, in place and out of place,
// with and without a mask, full, scattered, banded and absent geometry, and outputs past the
// streaming-store threshold. Pixels and depths are random, including the edge values the kernels
// branch on (0, −0, +inf, below the skip distance, beyond the table's last knot, saturated bytes).
#include <gtest/gtest.h>

#include <algorithm>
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
#include "core/render/kernel_dispatch.hpp"
#include "core/render/render_image.hpp"
#include "core/render/render_plan.hpp"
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

enum class Geometry { Full, Scattered, Band, None };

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
  const char* geo[] = {"full", "scattered", "band", "none"};
  return isa + " " + ops[static_cast<int>(c.op)] + " format " +
         std::to_string(static_cast<int>(c.format)) +
         (c.transfer == Transfer::Srgb ? " srgb " : " linear ") + std::to_string(c.width) + "x" +
         std::to_string(c.height) + " pad " + std::to_string(c.pad_px) +
         (c.in_place ? " in-place" : " out-of-place") + (c.mask ? " mask " : " ") +
         geo[static_cast<int>(c.geometry)];
}

// The depth values the kernels branch on, and ordinary ones (log-uniform 1 m – 2e6 m).
float random_depth(std::mt19937& rng, Geometry g, int x, int y, int w, int h) {
  if (g == Geometry::None) return (rng() & 1) ? 0.0f : kInf;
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
  o.airlight_rgb = {0.8, 0.9, 1.05};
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
        for (Geometry g : {Geometry::Full, Geometry::Scattered, Geometry::Band, Geometry::None})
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
  // Out-of-place float outputs of at least kStreamBytes take the streaming-store path.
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

}  // namespace
}  // namespace aerial
