// The frame loop through the C ABI: aerial_tracker_update returns the
// atmosphere and a filtered airlight that go straight into aerial_lut_fill and aerial_render_apply.
// Public header only.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "aerial/aerial.h"

namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr int kSize = 128;

struct Frame {
  std::vector<float> px;
  aerial_image_view view{};
};

Frame render_sky(double turbidity, aerial_direction sun,
                 int32_t sky_model = AERIAL_SKY_MODEL_PREETHAM) {
  Frame f;
  f.px.assign(kSize * kSize * 3, 0.0f);
  f.view.data = f.px.data();
  f.view.width = f.view.height = kSize;
  f.view.stride_bytes = kSize * 12;
  f.view.format = AERIAL_PIXEL_FORMAT_RGB32F;
  f.view.transfer = AERIAL_TRANSFER_FUNCTION_LINEAR;
  aerial_sky_render_desc d;
  aerial_sky_render_desc_defaults(&d);
  d.turbidity = turbidity;
  d.sun = sun;
  d.sky_model = sky_model;
  EXPECT_EQ(aerial_sky_render(&d, &f.view, nullptr), AERIAL_OK) << aerial_last_error();
  return f;
}

aerial_projection fisheye() {
  aerial_projection p;
  aerial_projection_defaults(&p);
  p.width = p.height = kSize;
  return p;
}

// The airlight of a rendered sky, from every pixel of its horizon band (elevation [0, 10°), the
// band of aerial_estimate_result.airlight_rgb): the solid-angle weighted quantiles q_c(level) of
// each channel. An equidistant fisheye pixel at zenith angle θ covers a solid angle ∝ sin θ / θ,
// and the library draws band directions uniformly in solid angle, so these are the quantiles of
// the distribution its 128 draws come from.
std::array<double, 3> band_quantile(const Frame& f, const aerial_projection& p, double level) {
  std::array<std::vector<std::pair<double, double>>, 3> v;  // (value, weight) per channel
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      aerial_direction d;
      int32_t valid = 0;
      EXPECT_EQ(aerial_projection_pixel_to_direction(&p, x + 0.5, y + 0.5, &d, &valid), AERIAL_OK);
      const double elevation = M_PI / 2 - d.zenith_rad;
      if (!valid || elevation < 0 || elevation >= 10 * kDeg) continue;
      const double w = std::sin(d.zenith_rad) / d.zenith_rad;
      for (int c = 0; c < 3; ++c) v[c].emplace_back(f.px[(y * kSize + x) * 3 + c], w);
    }
  std::array<double, 3> q{};
  for (int c = 0; c < 3; ++c) {
    EXPECT_GT(v[c].size(), 100u);
    std::sort(v[c].begin(), v[c].end());
    double total = 0, cum = 0;
    for (const auto& e : v[c]) total += e.second;
    q[c] = v[c].back().first;
    for (const auto& e : v[c])
      if ((cum += e.second) >= level * total) {
        q[c] = e.first;
        break;
      }
  }
  return q;
}

aerial_tracker* make_tracker(const aerial_tracker_options& o) {
  aerial_context* ctx = nullptr;
  EXPECT_EQ(aerial_context_create(nullptr, &ctx), AERIAL_OK);
  aerial_tracker* tr = nullptr;
  EXPECT_EQ(aerial_tracker_create(ctx, &o, &tr), AERIAL_OK) << aerial_last_error();
  aerial_context_destroy(ctx);
  return tr;
}

}  // namespace

TEST(TrackerFrameFlow, AtmosphereAndAirlightGoStraightIntoLutFillAndApply) {
  aerial_tracker_options o;
  ASSERT_EQ(aerial_tracker_options_defaults(&o), AERIAL_OK);
  o.observer_height_m = 250.0;  // not the defaults: the result must take them from the options
  o.scattering_model = AERIAL_SCATTERING_MODEL_ZHAO;
  o.airlight_time_constant_s = 0.5;
  aerial_tracker* tr = make_tracker(o);
  ASSERT_NE(tr, nullptr);
  const aerial_direction sun{40 * kDeg, 135 * kDeg};
  const Frame a = render_sky(3.0, sun), b = render_sky(6.0, sun);
  const aerial_projection proj = fisheye();

  // 1 s of sky A, then 3 s (6τ) of sky B, every 0.1 s.
  aerial_tracker_result r, rebuilt;
  aerial_estimate_result est;
  aerial_atmosphere atm, rebuilt_atm;
  std::array<double, 3> m_a{}, m_b{};
  const double t_last_a = 0.9;
  int lut_rebuilds = 0;
  double max_excess = 0;  // how far the airlight strays beyond the exponential envelope
  for (int k = 0; k < 40; ++k) {
    const double t = 0.1 * k;
    ASSERT_EQ(aerial_tracker_result_defaults(&r), AERIAL_OK);
    ASSERT_EQ(aerial_estimate_result_defaults(&est), AERIAL_OK);
    ASSERT_EQ(
        aerial_tracker_update(tr, k < 10 ? &a.view : &b.view, &proj, sun, t, nullptr, &r, &est),
        AERIAL_OK)
        << aerial_last_error();
    ASSERT_EQ(aerial_atmosphere_defaults(&atm), AERIAL_OK);
    ASSERT_EQ(aerial_tracker_atmosphere(tr, &atm), AERIAL_OK) << aerial_last_error();
    // The atmosphere is what an app would have restated by hand.
    EXPECT_EQ(atm.struct_size, sizeof(aerial_atmosphere));
    EXPECT_EQ(atm.turbidity, r.turbidity) << "frame " << k;
    EXPECT_EQ(atm.turbidity, r.attenuation_turbidity) << "frame " << k;
    EXPECT_EQ(atm.observer_height_m, o.observer_height_m);
    EXPECT_EQ(atm.scattering_model, o.scattering_model);
    EXPECT_EQ(r.sky_model, AERIAL_SKY_MODEL_PREETHAM);  // the estimate options' (NULL: default)
    if (r.lut_rebuilt) {
      EXPECT_EQ(atm.turbidity, r.lut_turbidity);  // refill with the atmosphere as is
      rebuilt = r;
      rebuilt_atm = atm;
      ++lut_rebuilds;
    }
    ASSERT_EQ(r.airlight_valid, 1) << "frame " << k;
    if (k == 0) {
      ASSERT_TRUE(est.flags & AERIAL_ESTIMATE_AIRLIGHT_SET);
      for (int c = 0; c < 3; ++c) m_a[c] = est.airlight_rgb[c];
    }
    if (k == 10) {
      ASSERT_EQ(r.estimated, 1);  // the sky changed
      ASSERT_TRUE(est.flags & AERIAL_ESTIMATE_AIRLIGHT_SET);
      for (int c = 0; c < 3; ++c) m_b[c] = est.airlight_rgb[c];
    }
    for (int c = 0; c < 3; ++c) {
      if (k < 10) {
        EXPECT_EQ(r.airlight_rgb[c], m_a[c]) << "frame " << k;  // one sky: its measurement
        continue;
      }
      // After the step the filter closes the gap as exp(−t/τ) (each frame of B measures m_B).
      const double envelope =
          std::fabs(m_a[c] - m_b[c]) * std::exp(-(t - t_last_a) / o.airlight_time_constant_s);
      max_excess = std::max(max_excess, std::fabs(r.airlight_rgb[c] - m_b[c]) - envelope);
    }
  }
  EXPECT_LE(max_excess, 1e-12 * std::fabs(m_a[0] - m_b[0]) + 1e-15);
  EXPECT_GE(lut_rebuilds, 2);  // the first frame and the step 3 → 6
  EXPECT_NEAR(r.turbidity, 6.0, 0.01);

  // The filtered airlight has converged to the rendered sky's. Tolerance: the library's airlight is
  // the k-th smallest (k = ⌈0.95·128⌉ = 122) of 128 band draws; the quantile level of that order
  // statistic is Beta(k, 129 − k): mean 0.946, σ 0.020. The fixed seed makes it one draw, so it
  // must lie within 4σ, between the band's exact quantiles q(0.866) and q(1) (a 4σ miss: p ≈ 6e-5
  // for a random seed), widened by what is left of the step after 3 s: |m_A − m_B|·e^(−6) (0.25 %).
  const auto lo = band_quantile(b, proj, 0.946 - 4 * 0.020), q95 = band_quantile(b, proj, 0.95),
             hi = band_quantile(b, proj, 1.0);
  const double transient = std::exp(-(3.9 - t_last_a) / o.airlight_time_constant_s);
  for (int c = 0; c < 3; ++c) {
    const double left = std::fabs(m_a[c] - m_b[c]) * transient * (1 + 1e-9);
    EXPECT_GE(r.airlight_rgb[c], lo[c] - left) << "channel " << c;
    EXPECT_LE(r.airlight_rgb[c], hi[c] + left) << "channel " << c;
    std::printf(
        "airlight[%d]: filtered %.6g (m_A %.6g, m_B %.6g), band q95 %.6g (%+.2f %%), "
        "bracket [%.6g, %.6g], step left %.3g\n",
        c, r.airlight_rgb[c], m_a[c], m_b[c], q95[c], 100 * (r.airlight_rgb[c] / q95[c] - 1), lo[c],
        hi[c], left);
  }

  // A frame without a usable sky (dark: no sample above the dark level) holds the atmosphere and
  // the airlight, bit for bit.
  std::vector<float> black(a.px.size(), 0.0f);
  aerial_image_view dark = a.view;
  dark.data = black.data();
  aerial_tracker_result held;
  aerial_tracker_result_defaults(&held);
  ASSERT_EQ(aerial_tracker_update(tr, &dark, &proj, sun, 4.0, nullptr, &held, nullptr), AERIAL_OK)
      << aerial_last_error();
  EXPECT_EQ(held.estimated, 0);
  EXPECT_EQ(held.airlight_valid, 1);
  EXPECT_EQ(std::memcmp(held.airlight_rgb, r.airlight_rgb, sizeof r.airlight_rgb), 0);
  aerial_atmosphere held_atm;
  aerial_atmosphere_defaults(&held_atm);
  ASSERT_EQ(aerial_tracker_atmosphere(tr, &held_atm), AERIAL_OK);
  EXPECT_EQ(held_atm.turbidity, atm.turbidity);
  EXPECT_EQ(held_atm.observer_height_m, atm.observer_height_m);
  EXPECT_EQ(held_atm.scattering_model, atm.scattering_model);

  // The returned atmosphere, unmodified, fills the same LUT and renders the same pixels as the
  // atmosphere restated by hand.
  aerial_context* ctx = nullptr;
  ASSERT_EQ(aerial_context_create(nullptr, &ctx), AERIAL_OK);
  aerial_atmosphere by_hand;
  aerial_atmosphere_defaults(&by_hand);
  by_hand.turbidity = rebuilt.lut_turbidity;
  by_hand.observer_height_m = o.observer_height_m;
  by_hand.scattering_model = o.scattering_model;
  aerial_lut_desc desc;
  aerial_lut_desc_defaults(&desc);
  uint64_t bytes = 0;
  ASSERT_EQ(aerial_lut_size_bytes(&desc, &bytes), AERIAL_OK);
  std::vector<unsigned char> lut1(bytes), lut2(bytes);
  ASSERT_EQ(aerial_lut_fill(ctx, &rebuilt_atm, &desc, lut1.data(), bytes), AERIAL_OK)
      << aerial_last_error();
  ASSERT_EQ(aerial_lut_fill(ctx, &by_hand, &desc, lut2.data(), bytes), AERIAL_OK);
  EXPECT_EQ(lut1, lut2);
  aerial_atmosphere defaults;  // premise: the options' atmosphere is not the default one
  aerial_atmosphere_defaults(&defaults);
  defaults.turbidity = rebuilt.lut_turbidity;
  std::vector<unsigned char> lut3(bytes);
  ASSERT_EQ(aerial_lut_fill(ctx, &defaults, &desc, lut3.data(), bytes), AERIAL_OK);
  EXPECT_NE(lut1, lut3);

  const int w = 64, h = 48;
  std::vector<float> scene(w * h * 3), depth(w * h), out1(w * h * 3), out2(w * h * 3);
  for (int i = 0; i < w * h; ++i) {
    depth[i] = 100.0f + 400.0f * i;  // 100 m to 1228 km: from clear to fully hazed
    for (int c = 0; c < 3; ++c) scene[i * 3 + c] = 0.1f + 0.2f * c + 0.0001f * (i % 97);
  }
  auto view = [&](std::vector<float>& v, int32_t format, int channels) {
    aerial_image_view iv{};
    iv.data = v.data();
    iv.width = w;
    iv.height = h;
    iv.stride_bytes = static_cast<int64_t>(w) * channels * 4;
    iv.format = format;
    iv.transfer = AERIAL_TRANSFER_FUNCTION_LINEAR;
    return iv;
  };
  aerial_image_view src = view(scene, AERIAL_PIXEL_FORMAT_RGB32F, 3),
                    dv = view(depth, AERIAL_PIXEL_FORMAT_R32F, 1),
                    d1 = view(out1, AERIAL_PIXEL_FORMAT_RGB32F, 3),
                    d2 = view(out2, AERIAL_PIXEL_FORMAT_RGB32F, 3);
  aerial_render_options ro;
  aerial_render_options_defaults(&ro);
  for (int c = 0; c < 3; ++c) ro.airlight_rgb[c] = r.airlight_rgb[c];
  by_hand.turbidity = r.turbidity;
  ASSERT_EQ(aerial_render_apply(ctx, &atm, &src, &dv, &d1, &ro, nullptr), AERIAL_OK)
      << aerial_last_error();
  ASSERT_EQ(aerial_render_apply(ctx, &by_hand, &src, &dv, &d2, &ro, nullptr), AERIAL_OK);
  EXPECT_EQ(std::memcmp(out1.data(), out2.data(), out1.size() * 4), 0);
  // Premise: apply did something, and the far pixels went to the airlight.
  EXPECT_NE(std::memcmp(out1.data(), scene.data(), out1.size() * 4), 0);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(out1[(w * h - 1) * 3 + c], r.airlight_rgb[c], 1e-3 * r.airlight_rgb[c]);
  aerial_context_destroy(ctx);
  aerial_tracker_destroy(tr);
}

TEST(TrackerFrameFlow, SkyModelIsTheEstimatesOne) {
  aerial_tracker_options o;
  aerial_tracker_options_defaults(&o);
  aerial_tracker* tr = make_tracker(o);
  const aerial_direction sun{40 * kDeg, 135 * kDeg};
  const Frame f = render_sky(4.0, sun, AERIAL_SKY_MODEL_HOSEK_WILKIE);
  const aerial_projection proj = fisheye();
  aerial_estimate_options eo;
  aerial_estimate_options_defaults(&eo);
  eo.sky_model = AERIAL_SKY_MODEL_HOSEK_WILKIE;
  aerial_tracker_result r;
  aerial_tracker_result_defaults(&r);
  aerial_estimate_result est;
  aerial_estimate_result_defaults(&est);
  ASSERT_EQ(aerial_tracker_update(tr, &f.view, &proj, sun, 0.0, &eo, &r, &est), AERIAL_OK)
      << aerial_last_error();
  EXPECT_EQ(r.sky_model, AERIAL_SKY_MODEL_HOSEK_WILKIE);
  EXPECT_EQ(est.sky_model, AERIAL_SKY_MODEL_HOSEK_WILKIE);
  aerial_atmosphere atm;
  aerial_atmosphere_defaults(&atm);
  ASSERT_EQ(aerial_tracker_atmosphere(tr, &atm), AERIAL_OK);
  EXPECT_EQ(atm.turbidity, est.attenuation_turbidity);  // the first measurement
  aerial_tracker_destroy(tr);
}

TEST(TrackerFrameFlow, DefaultsAndAirlightOptions) {
  aerial_tracker_result r;
  ASSERT_EQ(aerial_tracker_result_defaults(&r), AERIAL_OK);
  aerial_atmosphere a;
  aerial_atmosphere_defaults(&a);
  EXPECT_EQ(r.airlight_valid, 0);
  aerial_tracker_options o;
  aerial_tracker_options_defaults(&o);
  EXPECT_EQ(o.observer_height_m, a.observer_height_m);  // core's Atmosphere defaults
  EXPECT_EQ(o.scattering_model, a.scattering_model);
  EXPECT_GT(o.airlight_time_constant_s, 0);
  EXPECT_GT(o.airlight_outlier_ratio, 1);
  aerial_context* ctx = nullptr;
  ASSERT_EQ(aerial_context_create(nullptr, &ctx), AERIAL_OK);
  aerial_tracker* tr = nullptr;
  struct Bad {
    double time_constant_s, outlier_ratio;
    aerial_status
        status;  // a finite τ outside [0, 1e9] is out of domain; NaN, inf, ratio ≤ 1 invalid
  };
  const Bad bads[] = {{-1.0, 4.0, AERIAL_ERROR_OUT_OF_DOMAIN},
                      {NAN, 4.0, AERIAL_ERROR_INVALID_ARGUMENT},
                      {1.0, 1.0, AERIAL_ERROR_INVALID_ARGUMENT},
                      {1.0, 0.5, AERIAL_ERROR_INVALID_ARGUMENT},
                      {1.0, INFINITY, AERIAL_ERROR_INVALID_ARGUMENT}};
  for (const Bad& bad : bads) {
    o.airlight_time_constant_s = bad.time_constant_s;
    o.airlight_outlier_ratio = bad.outlier_ratio;
    EXPECT_EQ(aerial_tracker_create(ctx, &o, &tr), bad.status)
        << bad.time_constant_s << " " << bad.outlier_ratio;
    EXPECT_NE(std::string(aerial_last_error()).find("options.airlight_"), std::string::npos)
        << aerial_last_error();
    EXPECT_EQ(tr, nullptr);
  }
  // An older options struct (before the airlight fields) reads their defaults: the invalid values
  // behind its struct_size (the last ones above) are not read.
  o.struct_size = offsetof(aerial_tracker_options, airlight_time_constant_s);
  EXPECT_EQ(aerial_tracker_create(ctx, &o, &tr), AERIAL_OK) << aerial_last_error();
  aerial_tracker_destroy(tr);
  tr = nullptr;
  o.struct_size = offsetof(aerial_tracker_options, airlight_time_constant_s) - 1;  // cuts a field
  EXPECT_EQ(aerial_tracker_create(ctx, &o, &tr), AERIAL_ERROR_INVALID_ARGUMENT);
  aerial_context_destroy(ctx);
}

// Struct-size probe of the tracker result (tests/c/struct_size_probe_test.c probes every struct;
// this one also checks what is written): the tracker result takes exactly its 1.0 size (every
// other struct_size is INVALID_ARGUMENT and nothing is written), and this frame's estimate
// (aerial_tracker_update's `estimate`) is written in whole fields inside its struct_size, from the
// end of turbidity up to sizeof; a larger one is refused.
TEST(TrackerFrameFlow, ResultStructSizeProbe) {
  constexpr unsigned char kPattern = 0xA5;
  aerial_tracker_options o;
  aerial_tracker_options_defaults(&o);
  o.max_skip_s = 0;  // every frame estimated: the estimate is written each time
  aerial_tracker* tr = make_tracker(o);
  const aerial_direction sun{40 * kDeg, 135 * kDeg};
  const Frame f = render_sky(3.0, sun);
  const aerial_projection proj = fisheye();
  int frame = 0;
  for (std::size_t size = 4; size <= sizeof(aerial_tracker_result) + 8; ++size) {
    std::vector<unsigned char> buf(sizeof(aerial_tracker_result) + 16, kPattern);
    const uint32_t size32 = static_cast<uint32_t>(size);
    std::memcpy(buf.data(), &size32, sizeof size32);
    const std::vector<unsigned char> before = buf;
    const aerial_status s =
        aerial_tracker_update(tr, &f.view, &proj, sun, 0.1 * frame++, nullptr,
                              reinterpret_cast<aerial_tracker_result*>(buf.data()), nullptr);
    // Accepted: the 1.0 size (up to airlight_rgb) through this library's; written: the whole
    // versions inside the size (1.0, then the one that appended measurement_held and
    // filter_restarted together).
    const std::size_t v1_0 = offsetof(aerial_tracker_result, measurement_held);
    if (size < v1_0 || size > sizeof(aerial_tracker_result)) {
      EXPECT_EQ(s, AERIAL_ERROR_INVALID_ARGUMENT) << "struct_size " << size;
      EXPECT_EQ(buf, before) << "struct_size " << size << ": written";
      continue;
    }
    ASSERT_EQ(s, AERIAL_OK) << "struct_size " << size << ": " << aerial_last_error();
    const std::size_t whole = size >= sizeof(aerial_tracker_result) ? size : v1_0;
    for (std::size_t i = whole; i < buf.size(); ++i)
      ASSERT_EQ(buf[i], kPattern) << "struct_size " << size << ": byte " << i << " written";
    ASSERT_NE(buf[whole - 1], kPattern) << "struct_size " << size << ": last whole field unwritten";
  }
  // The estimate's whole fields (capi/src/estimate_convert.hpp's list, restated from the header).
#define F(f) offsetof(aerial_estimate_result, f) + sizeof(((aerial_estimate_result*)0)->f)
  const std::size_t ends[] = {F(struct_size),
                              F(turbidity),
                              F(turbidity_sigma),
                              F(termination),
                              F(iterations),
                              F(initial_cost),
                              F(final_cost),
                              F(samples_used),
                              F(inliers),
                              F(robust_used),
                              F(flags),
                              F(sun),
                              F(airlight_rgb),
                              F(sky_model),
                              F(circumsolar_excluded),
                              F(ground_albedo),
                              F(attenuation_turbidity),
                              F(attenuation_turbidity_sigma),
                              F(residual_rms),
                              F(model_sigma),
                              F(response_exponent),
                              F(response_exponent_sigma),
                              F(turbidity_response_correlation),
                              F(turbidity_sigma_fit),
                              F(turbidity_sigma_sky),
                              F(sun_mismatch_cost_ratio)};
#undef F
  for (std::size_t size = 4; size <= sizeof(aerial_estimate_result) + 8; ++size) {
    aerial_tracker_result r;
    aerial_tracker_result_defaults(&r);
    std::vector<unsigned char> buf(sizeof(aerial_estimate_result) + 16, kPattern);
    const uint32_t size32 = static_cast<uint32_t>(size);
    std::memcpy(buf.data(), &size32, sizeof size32);
    const std::vector<unsigned char> before = buf;
    const aerial_status s =
        aerial_tracker_update(tr, &f.view, &proj, sun, 0.1 * frame++, nullptr, &r,
                              reinterpret_cast<aerial_estimate_result*>(buf.data()));
    if (size < ends[1] || size > sizeof(aerial_estimate_result)) {
      EXPECT_EQ(s, AERIAL_ERROR_INVALID_ARGUMENT) << "estimate struct_size " << size;
      EXPECT_EQ(buf, before) << "estimate struct_size " << size << ": written";
      continue;
    }
    ASSERT_EQ(s, AERIAL_OK) << "estimate struct_size " << size << ": " << aerial_last_error();
    std::size_t whole = 0;
    for (std::size_t e : ends)
      if (e <= size) whole = e;
    for (std::size_t i = whole; i < buf.size(); ++i)
      ASSERT_EQ(buf[i], kPattern) << "estimate struct_size " << size << ": byte " << i;
    double t = 0;
    std::memcpy(&t, buf.data() + offsetof(aerial_estimate_result, turbidity), sizeof t);
    EXPECT_NEAR(t, 3.0, 0.1) << "estimate struct_size " << size;
  }
  aerial_tracker_destroy(tr);
}
