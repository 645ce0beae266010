// The tables behind the CPU render kernels: exact 8-bit sRGB encoding by bins, the float Γ table
// against Eq. 17, and the per-context render cache.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <thread>
#include <vector>

#include "core/common/error.hpp"
#include "core/common/srgb.hpp"
#include "core/context/context.hpp"
#include "core/render/attenuation.hpp"
#include "core/render/gamma_table.hpp"
#include "core/render/render_atmosphere.hpp"
#include "core/render/render_cache.hpp"
#include "core/render/render_plan.hpp"
#include "core/render/srgb_codec.hpp"

namespace aerial {
namespace {

float next_up(float v) { return std::nextafter(v, 2.0f); }
float next_down(float v) { return std::nextafter(v, -1.0f); }

// Smallest float in (0, 1] that srgb_encode_u8 maps above code c.
float reference_transition(int c) {
  float lo = 0.0f, hi = 1.0f;
  while (next_up(lo) < hi) {
    std::uint32_t lb, hb;
    std::memcpy(&lb, &lo, 4);
    std::memcpy(&hb, &hi, 4);
    const std::uint32_t mb = lb + (hb - lb) / 2;
    float mid;
    std::memcpy(&mid, &mb, 4);
    if (mid == lo || mid == hi) break;
    (srgb_encode_u8(mid) > c ? hi : lo) = mid;
  }
  return hi;
}

void expect_same_code(float v) {
  const SrgbEncodeTable& t = srgb_encode_table();
  ASSERT_EQ(static_cast<int>(srgb_encode_fast(t, v)), static_cast<int>(srgb_encode_u8(v)))
      << "v = " << v;
}

// Both encoders are monotone step functions; they agree everywhere if they agree on both sides of
// every step of either: the reference's 255 transitions, every bin boundary, every bin threshold.
TEST(SrgbEncodeFast, MatchesReferenceAtEveryStep) {
  for (int c = 0; c < 255; ++c) {
    const float t = reference_transition(c);
    for (float v : {t, next_up(t), next_down(t), next_down(next_down(t))}) expect_same_code(v);
  }
  const SrgbEncodeTable& table = srgb_encode_table();
  auto from_bits = [](std::uint32_t b) {
    float v;
    std::memcpy(&v, &b, 4);
    return v;
  };
  for (int b = 0; b <= kSrgbEncodeBins; ++b) {
    const std::uint32_t first =
        kSrgbEncodeLoBits + (static_cast<std::uint32_t>(b) << kSrgbEncodeShift);
    const float v = from_bits(first);  // a bin edge
    for (float u : {v, next_up(v), next_down(v)}) expect_same_code(u);
    if (b < kSrgbEncodeBins && (table.entry[b] & 0xFFFFu) != kSrgbEncodeNoThreshold) {
      const float t = from_bits(first + (table.entry[b] & 0xFFFFu));
      for (float u : {t, next_up(t), next_down(t)}) expect_same_code(u);
    }
  }
}

TEST(SrgbEncodeFast, RandomAndSpecialValues) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 200000; ++i) expect_same_code(u(rng));
  // log-uniform over the small values, where the bins are narrow
  for (int i = 0; i < 200000; ++i) expect_same_code(std::exp2(-20.0f * u(rng)));
  for (float v : {0.0f, -0.0f, -1.0f, 1.0f, 1.5f, std::numeric_limits<float>::infinity(),
                  -std::numeric_limits<float>::infinity(), 1e-30f, 1.2e-4f, 1.5e-4f, 0.99999994f})
    expect_same_code(v);
  EXPECT_EQ(srgb_encode_fast(srgb_encode_table(), std::numeric_limits<float>::quiet_NaN()), 0);
}

TEST(SrgbEncodeFast, RoundTripsEveryCode) {
  const auto& dec = srgb_decode_table();
  for (int c = 0; c < 256; ++c) EXPECT_EQ(srgb_encode_fast(srgb_encode_table(), dec[c]), c);
}

// The AVX-512 encode's code word (fast_kernels.inc, srgb_word16 and srgb_word16_linear), lane by
// lane in scalar IEEE arithmetic (fmaf rounds once, like the vector FMAs), against its exact value
// 2^16·255·encode(x) + 2^15 + G on every float in [2^-13, 1). Its decided lanes are right only if
// the rounded word errs by less than the guard G; the margin is printed (srgb_codec.hpp quotes it).
// Runs on any CPU, so the guard is checked where the AVX-512 kernels cannot run.
TEST(SrgbEncodePoly, ErrsWithinTheGuardOnEveryFloat) {
  const SrgbEncodePoly& t = srgb_encode_poly();
  std::uint32_t linear_below;
  std::memcpy(&linear_below, &kSrgbPolyLinearBelow, 4);
  double worst = 0.0;
  float worst_at = 0.0f;
  for (std::uint32_t bits = kSrgbEncodeLoBits; bits < 0x3F800000u; ++bits) {
    float x, m;
    std::memcpy(&x, &bits, 4);
    const std::uint32_t mbits = (bits & 0x007FFFFFu) | 0x3F800000u;
    std::memcpy(&m, &mbits, 4);
    const int j = static_cast<int>(bits >> (23 - kSrgbPolyIntervalsLog2)) &
                  ((1 << kSrgbPolyIntervalsLog2) - 1);
    const int e = static_cast<int>(bits >> 23) & 15;
    const float w =
        bits < linear_below
            ? std::fmaf(x, kSrgbPolyLinearScale, kSrgbWordLinearOffset)
            : std::fmaf(std::fmaf(std::fmaf(t.coef[2][j], m, t.coef[1][j]), m, t.coef[0][j]),
                        t.scale[e], -kSrgbWordOffset);
    const double exact = 65536.0 * 255.0 * srgb_encode(x) + 32768 + kSrgbPolyGuard;
    const double err = std::fabs(std::nearbyint(static_cast<double>(w)) - exact);  // cvtps2dq
    if (err > worst) worst = err, worst_at = x;
  }
  std::printf(
      "sRGB encode polynomial: the code word errs by at most %.2f units of 2^-16 codes "
      "(at x = %.9g); guard %d\n",
      worst, worst_at, kSrgbPolyGuard);
  EXPECT_LT(worst, kSrgbPolyGuard);
}

// A synthetic, deliberately non-physical Γ: two exponentials per channel with different weights.
GammaFunction synthetic_gamma() {
  return [](double s) {
    return std::array<double, 3>{0.3 * std::exp(-2e-5 * s) + 0.7 * std::exp(-9e-5 * s),
                                 0.5 * std::exp(-4e-5 * s) + 0.5 * std::exp(-1.3e-4 * s),
                                 0.9 * std::exp(-7e-5 * s) + 0.1 * std::exp(-3e-3 * s)};
  };
}

// Design bound of the table (gamma_table.hpp): 0.068·2^−12 = 1.7e-5 from interpolation, plus
// float rounding of the knots and of the lerp (≤ 3 ulp of 1 ≈ 2e-7).
constexpr double kTableTolerance = 1.8e-5;

double max_table_error(const GammaFunction& gamma) {
  const GammaTable table(gamma);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> log_s(-4.0, 8.0);
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const float s = static_cast<float>(std::pow(10.0, log_s(rng)));
    float g[3];
    table.lookup(s, g);
    const auto e = gamma(s);
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(g[c] - e[c]));
  }
  for (float s : {0.0f, std::numeric_limits<float>::infinity(), 1e30f}) {
    float g[3];
    table.lookup(s, g);
    const auto e = gamma(std::isinf(s) ? 1e300 : s);
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(g[c] - e[c]));
  }
  return worst;
}

TEST(GammaTable, SyntheticWithinDesignBound) {
  EXPECT_LT(max_table_error(synthetic_gamma()), kTableTolerance);
}

TEST(GammaTable, PhysicalWithinDesignBound) {
  const Context ctx(5.0, 1);
  for (double t : {1.0, 1.9, 4.36, 12.0, 60.0}) {
    for (ScatteringModel m : {ScatteringModel::Morales2014, ScatteringModel::Zhao}) {
      Atmosphere a;
      a.turbidity = t;
      a.model = m;
      a.observer_height_m = 350.0;
      const AttenuationModel model(ctx.response(), a);
      EXPECT_LT(max_table_error([&](double s) { return model.gamma(s); }), kTableTolerance)
          << "T = " << t;
    }
  }
}

TEST(GammaTable, RangeCoversTheHaze) {
  const GammaTable table(synthetic_gamma());
  const auto g = synthetic_gamma();
  const auto lo = g(table.distance_lo_m());
  const auto hi = g(table.distance_hi_m());
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(1.0 - lo[c], GammaTable::kNearHaze);
    EXPECT_LT(hi[c], GammaTable::kFarGamma);
  }
  EXPECT_LT(table.knot_count(), 4096);  // stays a few tens of KB
}

// The flag the 8-bit apply kernels bound a block's Γ with: set for Eq. 17 (physical and
// synthetic), cleared by one knot that rises.
TEST(GammaTable, NonIncreasingIsDetected) {
  EXPECT_TRUE(GammaTable(synthetic_gamma()).non_increasing());
  const Context ctx(5.0, 1);
  Atmosphere a;
  a.turbidity = 4.36;
  const AttenuationModel model(ctx.response(), a);
  EXPECT_TRUE(GammaTable([&](double s) { return model.gamma(s); }).non_increasing());
  const auto g = synthetic_gamma();
  const GammaTable bumped([&](double s) {
    auto v = g(s);
    if (s > 900.0 && s < 1000.0) v[1] = std::min(1.0, v[1] * 1.5);  // a rise in green only
    return v;
  });
  EXPECT_FALSE(bumped.non_increasing());
}

// Plan::apply_above_linear_bits: from the knot it names on, A − A·Γ (the least value apply can
// give, in the kernels' float operations) is at or above the sRGB linear segment in every
// channel, at the knots and between them; at the knot before, it is not.
TEST(RenderPlan, ApplyAboveLinearBitsIsTheFirstSuchKnot) {
  const GammaTable table(synthetic_gamma());
  for (const std::array<float, 3>& a :
       {std::array<float, 3>{0.8f, 0.85f, 0.9f}, std::array<float, 3>{0.05f, 0.3f, 1.0f}}) {
    const std::uint32_t bits = render::apply_above_linear_bits(table, a.data());
    ASSERT_NE(bits, ~0u);
    auto least = [&](std::uint32_t b) {  // min over channels of A − A·Γ at the depth with bits b
      float s, g[3];
      std::memcpy(&s, &b, 4);
      table.lookup(s, g);
      float m = 1e30f;
      for (int c = 0; c < 3; ++c) m = std::min(m, a[c] - a[c] * g[c]);
      return m;
    };
    for (std::uint32_t b = bits; b < bits + (64u << GammaTable::kShift); b += 977)
      EXPECT_GE(least(b), kSrgbPolyLinearBelow);
    EXPECT_LT(least(bits - (1u << GammaTable::kShift)), kSrgbPolyLinearBelow);
  }
  // A rising table gives no such bound.
  const auto g = synthetic_gamma();
  const GammaTable bumped([&](double s) {
    auto v = g(s);
    if (s > 900.0 && s < 1000.0) v[1] = std::min(1.0, v[1] * 1.5);
    return v;
  });
  const float a[3] = {0.8f, 0.85f, 0.9f};
  EXPECT_EQ(render::apply_above_linear_bits(bumped, a), ~0u);
}

TEST(RenderAtmosphere, SkipDistanceIsTheHazeThreshold) {
  const auto a = make_render_atmosphere(synthetic_gamma());
  const auto below = synthetic_gamma()(a->skip_distance_m);
  const auto above = synthetic_gamma()(a->skip_distance_m * 1.001);
  const double haze_below = 1.0 - std::min({below[0], below[1], below[2]});
  const double haze_above = 1.0 - std::min({above[0], above[1], above[2]});
  EXPECT_LT(haze_below, kSkipHaze);
  EXPECT_GE(haze_above, kSkipHaze);
}

TEST(RenderCache, ReusesAndClears) {
  Context ctx(5.0, 1);
  Atmosphere a;
  a.turbidity = 3.0;
  auto first = ctx.render_cache().get(ctx.response(), a);
  auto again = ctx.render_cache().get(ctx.response(), a);
  EXPECT_EQ(first.get(), again.get());
  EXPECT_EQ(ctx.render_cache().builds(), 1u);
  a.turbidity = 3.5;
  auto other = ctx.render_cache().get(ctx.response(), a);
  EXPECT_NE(first.get(), other.get());
  ctx.render_cache().clear();
  EXPECT_EQ(ctx.render_cache().size(), 0u);
  float g[3];
  first->table.lookup(1000.0f, g);  // an entry held by a caller outlives clear()
  EXPECT_GT(g[0], 0.0f);
}

TEST(RenderCache, ConcurrentGetBuildsOnce) {
  Context ctx(5.0, 1);
  Atmosphere a;
  a.turbidity = 2.7;
  std::vector<std::thread> threads;
  std::vector<const RenderAtmosphere*> got(8);
  for (int i = 0; i < 8; ++i)
    threads.emplace_back([&, i] { got[i] = ctx.render_cache().get(ctx.response(), a).get(); });
  for (auto& t : threads) t.join();
  for (int i = 1; i < 8; ++i) EXPECT_EQ(got[i], got[0]);
  EXPECT_EQ(ctx.render_cache().builds(), 1u);
}

TEST(RenderCache, RejectsBadAtmosphere) {
  Context ctx(5.0, 1);
  Atmosphere a;
  a.turbidity = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ctx.render_cache().get(ctx.response(), a), Error);
  EXPECT_EQ(ctx.render_cache().size(), 0u);
}

}  // namespace
}  // namespace aerial
