// The video tracker: filtering, skipping unchanged skies, LUT rebuilds only when Γ moves.
#include "core/estimate/turbidity_tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/common/error.hpp"
#include "core/estimate/frame_estimate.hpp"
#include "core/render/attenuation.hpp"
#include "core/sky/sky_render.hpp"
#include "core/spectral/sensitivity.hpp"

using namespace aerial;

namespace {

struct Frame {
  std::vector<float> pixels;
  ImageView view;
};

Frame render(double turbidity, const Direction& sun, const Projection& p) {
  Frame f;
  f.pixels.assign(static_cast<std::size_t>(p.width) * p.height * 3, 0.0f);
  f.view.data = f.pixels.data();
  f.view.width = p.width;
  f.view.height = p.height;
  f.view.stride_bytes = p.width * 12;
  f.view.format = PixelFormat::RGB32F;
  f.view.transfer = Transfer::Linear;
  SkyRenderParams params;
  params.turbidity = turbidity;
  params.sun = sun;
  render_sky(params, p, f.view);
  return f;
}

Projection fisheye() {
  Projection p;
  p.width = p.height = 256;
  return p;
}

const CameraResponse& response() {
  static const CameraResponse r = make_response(builtin_camera("srgb"), make_grid(5));
  return r;
}

}  // namespace

TEST(Tracker, StaticSkyIsEstimatedOnceThenSkipped) {
  const Projection p = fisheye();
  const Projector proj(p);
  const Direction sun{0.7, 2.0};
  const Frame f = render(3.0, sun, p);
  TrackerOptions o;
  TurbidityTracker tracker(response(), o);
  SkySamplerOptions s;
  TurbidityEstimateOptions e;
  int estimated = 0, rebuilt = 0;
  for (int k = 0; k < 20; ++k) {
    const TrackerUpdate u = tracker.update(f.view, proj, sun, k / 30.0, s, e);
    estimated += u.estimated;
    rebuilt += u.lut_rebuilt;
    // Float frames of model data: the estimate is T to the fit's precision (Table 1's float bound).
    EXPECT_NEAR(u.turbidity, 3.0, 0.002);
    if (k == 0) EXPECT_EQ(u.lut_turbidity, u.turbidity);  // the first frame defines the LUT
  }
  EXPECT_EQ(estimated, 1);  // the sky did not change: one estimate, 19 skipped
  EXPECT_EQ(rebuilt, 1);    // and one LUT
}

TEST(Tracker, ReestimatesWhenTheSkyChangesAndRebuildsTheLutOnlyWhenGammaMoves) {
  const Projection p = fisheye();
  const Projector proj(p);
  const Direction sun{0.7, 2.0};
  const Frame a = render(3.0, sun, p), b = render(6.0, sun, p);
  TrackerOptions o;
  o.process_noise_per_sqrt_s = 10.0;  // follow quickly: this test is about decisions, not smoothing
  TurbidityTracker tracker(response(), o);
  SkySamplerOptions s;
  TurbidityEstimateOptions e;
  tracker.update(a.view, proj, sun, 0.0, s, e);
  const TrackerUpdate u = tracker.update(b.view, proj, sun, 1.0, s, e);
  EXPECT_TRUE(u.sky_changed);
  EXPECT_TRUE(u.estimated);
  EXPECT_TRUE(u.lut_rebuilt);
  EXPECT_NEAR(u.turbidity, 6.0, 0.05);
  // A T change too small to move Γ by 1/1024 leaves the LUT alone.
  const AttenuationModel m1(response(), Atmosphere{6.0, 0, ScatteringModel::Morales2014});
  const AttenuationModel m2(response(), Atmosphere{6.0005, 0, ScatteringModel::Morales2014});
  double dg = 0;
  for (double d = 100; d < 1e5; d *= 1.5)
    for (int c = 0; c < 3; ++c) dg = std::max(dg, std::fabs(m1.gamma(d)[c] - m2.gamma(d)[c]));
  ASSERT_LT(dg, 1.0 / 1024);  // premise of the next step
  const TrackerUpdate same = tracker.update(b.view, proj, sun, 60.0, s, e);  // stale: re-estimated
  EXPECT_TRUE(same.estimated);
  EXPECT_FALSE(same.lut_rebuilt);
}

TEST(Tracker, SkippingDoesNotChangeTheOutput) {
  // A step 3 → 5 followed by a static sky, tracked twice: skipping unchanged frames, and
  // re-estimating every frame (max_skip_s = 0). The filtered outputs are identical.
  const Projection p = fisheye();
  const Projector proj(p);
  const Direction sun{0.7, 2.0};
  const Frame a = render(3.0, sun, p), b = render(5.0, sun, p);
  TrackerOptions always;
  always.max_skip_s = 0.0;
  TurbidityTracker skipping(response(), TrackerOptions{}), estimating(response(), always);
  SkySamplerOptions s;
  TurbidityEstimateOptions e;
  TrackerUpdate u1, u2;
  for (int k = 0; k < 12; ++k) {
    const ImageView& f = k < 2 ? a.view : b.view;
    u1 = skipping.update(f, proj, sun, k * 0.5, s, e);
    u2 = estimating.update(f, proj, sun, k * 0.5, s, e);
    EXPECT_DOUBLE_EQ(u1.turbidity, u2.turbidity) << "frame " << k;
    EXPECT_DOUBLE_EQ(u1.turbidity_sigma, u2.turbidity_sigma) << "frame " << k;
    // The airlight too: skipped frames measure it as an estimate would.
    ASSERT_TRUE(u1.airlight_valid && u2.airlight_valid);
    for (int c = 0; c < 3; ++c)
      EXPECT_DOUBLE_EQ(u1.airlight_rgb[c], u2.airlight_rgb[c]) << "frame " << k << " channel " << c;
  }
  EXPECT_EQ(skipping.estimates(), 2);  // the first frame and the step
  EXPECT_EQ(estimating.estimates(), 12);
  EXPECT_NEAR(u1.turbidity, 5.0, 0.01);  // converged after the step
}

TEST(Tracker, OneFrameJumpIsHeldAndTwoAgreeingFramesRestartTheFilter) {
  // T = 3, one frame of T = 12 (a flare, a misread frame), T = 3 again, then a real change to 6
  // that persists. Float model skies: every σ_m is the floor (0.01), so each jump is hundreds of σ.
  const Projection p = fisheye();
  const Projector proj(p);
  const Direction sun{0.7, 2.0};
  const Frame a = render(3.0, sun, p), glitch = render(12.0, sun, p), b = render(6.0, sun, p);
  TurbidityTracker tracker(response(), TrackerOptions{});
  SkySamplerOptions s;
  TurbidityEstimateOptions e;
  const ImageView* frames[] = {&a.view, &glitch.view, &a.view, &a.view, &b.view, &b.view};
  std::vector<TrackerUpdate> u;
  for (int k = 0; k < 6; ++k) u.push_back(tracker.update(*frames[k], proj, sun, k, s, e));
  // Float frames of model data: T to the fit's precision (Table 1's float bound).
  constexpr double kFitPrecision = 0.002;
  ASSERT_TRUE(u[1].estimated);
  EXPECT_TRUE(u[1].measurement_held);  // the jump is held: the state stays at 3
  EXPECT_NEAR(u[1].turbidity, 3.0, kFitPrecision);
  EXPECT_FALSE(u[1].lut_rebuilt);
  EXPECT_FALSE(u[2].measurement_held);  // 3 again: the held 12 is dropped
  EXPECT_FALSE(u[2].filter_restarted);
  EXPECT_NEAR(u[3].turbidity, 3.0, kFitPrecision);
  EXPECT_TRUE(u[4].measurement_held);  // the change to 6: held for one frame
  EXPECT_NEAR(u[4].turbidity, 3.0, kFitPrecision);
  EXPECT_TRUE(u[5].filter_restarted);  // confirmed by the next frame (skipped: the same sky)
  EXPECT_FALSE(u[5].estimated);
  EXPECT_NEAR(u[5].turbidity, 6.0, kFitPrecision);
  EXPECT_TRUE(u[5].lut_rebuilt);
  EXPECT_EQ(tracker.estimates(), 4);  // frames 0, 1, 2 and 4
}

TEST(Tracker, FilterFusesNoisyMeasurements) {
  // Measurements alternate 4.0/4.4 with σ = 0.2: the filtered T stays between them and its σ
  // drops below a single measurement's.
  const Projection p = fisheye();
  const Projector proj(p);
  const Direction sun{0.7, 2.0};
  const Frame a = render(4.0, sun, p), b = render(4.4, sun, p);
  TrackerOptions o;
  o.measurement_sigma_min = 0.2;
  o.process_noise_per_sqrt_s = 0.001;
  TurbidityTracker tracker(response(), o);
  SkySamplerOptions s;
  TurbidityEstimateOptions e;
  TrackerUpdate u;
  for (int k = 0; k < 10; ++k) u = tracker.update(k % 2 ? b.view : a.view, proj, sun, k, s, e);
  EXPECT_EQ(tracker.estimates(), 10);
  EXPECT_GT(u.turbidity, 4.05);
  EXPECT_LT(u.turbidity, 4.35);
  EXPECT_LT(u.turbidity_sigma, 0.2 / 2);  // 10 fused measurements: ≈ 0.2/√10
}

TEST(Tracker, BadInput) {
  TrackerOptions o;
  o.probe_count = 0;
  EXPECT_THROW(TurbidityTracker(response(), o), Error);
  o = TrackerOptions{};
  o.lut_tolerance = NAN;
  EXPECT_THROW(TurbidityTracker(response(), o), Error);
  const Projection p = fisheye();
  const Projector proj(p);
  const Direction sun{0.7, 2.0};
  const Frame f = render(3.0, sun, p);
  TurbidityTracker tracker(response(), TrackerOptions{});
  SkySamplerOptions s;
  TurbidityEstimateOptions e;
  tracker.update(f.view, proj, sun, 5.0, s, e);
  EXPECT_THROW(tracker.update(f.view, proj, sun, 4.0, s, e), Error);  // time went backwards
  std::vector<float> black(256 * 256 * 3, 0.0f);
  ImageView dark = f.view;
  dark.data = black.data();
  TurbidityTracker fresh(response(), TrackerOptions{});
  EXPECT_THROW(fresh.update(dark, proj, sun, 0.0, s, e), Error);  // no sky ever: NoData
  // A dark frame after a good one is a skipped measurement, not an error.
  const TrackerUpdate u = tracker.update(dark, proj, sun, 6.0, s, e);
  EXPECT_FALSE(u.estimated);
  EXPECT_NEAR(u.turbidity, 3.0, 0.002);
}

namespace {

// Y of an airlight with the sampler's default weights (the tracker's outlier test).
double luminance(const std::array<double, 3>& a) {
  const std::array<double, 3> w = SkySamplerOptions{}.luminance_weights;
  return w[0] * a[0] + w[1] * a[1] + w[2] * a[2];
}

std::array<double, 3> measured_airlight(const Frame& f, const Projector& proj) {
  std::array<double, 3> a{};
  EXPECT_TRUE(measure_frame_airlight(f.view, proj, nullptr, &a));
  return a;
}

// Multiplies the pixels below `elevation_rad` (the bottom of the horizon band, under the
// estimator's 5° minimum elevation) by `gain`: a glint or a lamp the airlight must not follow.
Frame brighten_horizon(Frame f, const Projection& p, double elevation_rad, float gain) {
  const Projector proj(p);
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) {
      glm::dvec3 v;
      if (!proj.pixel_to_vector(x + 0.5, y + 0.5, &v) || v.z < 0 || v.z >= std::sin(elevation_rad))
        continue;
      for (int c = 0; c < 3; ++c)
        f.pixels[(static_cast<std::size_t>(y) * p.width + x) * 3 + c] *= gain;
    }
  f.view.data = f.pixels.data();
  return f;
}

}  // namespace

TEST(Tracker, ReportsTheAtmosphereOfItsOptions) {
  const Projection p = fisheye();
  const Projector proj(p);
  const Direction sun{0.7, 2.0};
  const Frame f = render(4.0, sun, p);
  TrackerOptions o;
  o.observer_height_m = 350.0;
  o.model = ScatteringModel::Zhao;
  TurbidityTracker tracker(response(), o);
  SkySamplerOptions s;
  TurbidityEstimateOptions e;
  e.sky_model = SkyModel::HosekWilkie;
  for (int k = 0; k < 3; ++k) {
    const TrackerUpdate u = tracker.update(f.view, proj, sun, k * 0.1, s, e);
    EXPECT_EQ(u.atmosphere.turbidity, u.turbidity);  // the filtered attenuation T, exactly
    EXPECT_EQ(u.atmosphere.observer_height_m, 350.0);
    EXPECT_EQ(u.atmosphere.model, ScatteringModel::Zhao);
    EXPECT_EQ(u.sky_model, SkyModel::HosekWilkie);
  }
  // Defaults are core's Atmosphere defaults.
  EXPECT_EQ(TrackerOptions{}.observer_height_m, Atmosphere{}.observer_height_m);
  EXPECT_EQ(TrackerOptions{}.model, Atmosphere{}.model);
}

TEST(Tracker, AirlightFollowsAStepWithItsTimeConstant) {
  // Sky A (T = 3) for 1 s, then sky B (T = 6). Each frame's measurement is the same while the sky
  // is (fixed seed), so the filter's output is known exactly: A − m_B = (m_A − m_B)·exp(−t/τ),
  // t the time since the last A frame, whatever the frame times.
  const Projection p = fisheye();
  const Projector proj(p);
  const Direction sun{0.7, 2.0};
  const Frame a = render(3.0, sun, p), b = render(6.0, sun, p);
  const auto m_a = measured_airlight(a, proj), m_b = measured_airlight(b, proj);
  const double ratio = luminance(m_b) / luminance(m_a);
  ASSERT_GT(std::fabs(ratio - 1), 0.05) << "premise: the two skies' airlights differ";
  ASSERT_LT(std::max(ratio, 1 / ratio), TrackerOptions{}.airlight_outlier_ratio)
      << "premise: the step is not an outlier";
  TrackerOptions o;
  o.airlight_time_constant_s = 0.8;
  TurbidityTracker tracker(response(), o);
  SkySamplerOptions s;
  TurbidityEstimateOptions e;
  const double t_last_a = 0.9;  // frames 0–9 of A every 0.1 s, then B at uneven steps
  double t = 0;
  for (int k = 0; t < t_last_a + 8 * o.airlight_time_constant_s; ++k) {
    if (k > 0) t += k < 10 ? 0.1 : 0.03 * (1 + k % 4);
    const TrackerUpdate u = tracker.update(k < 10 ? a.view : b.view, proj, sun, t, s, e);
    ASSERT_TRUE(u.airlight_valid);
    EXPECT_TRUE(u.airlight_fused) << "frame " << k;
    const double decay = k < 10 ? 0.0 : std::exp(-(t - t_last_a) / o.airlight_time_constant_s);
    for (int c = 0; c < 3; ++c) {
      const double want = k < 10 ? m_a[c] : m_b[c] + (m_a[c] - m_b[c]) * decay;
      EXPECT_NEAR(u.airlight_rgb[c], want, 1e-12 * std::fabs(m_a[c] - m_b[c]) + 1e-15)
          << "frame " << k << " t " << t << " channel " << c;
    }
  }
  // τ = 0: no smoothing, the output is the frame's measurement.
  o.airlight_time_constant_s = 0;
  TurbidityTracker raw(response(), o);
  raw.update(a.view, proj, sun, 0.0, s, e);
  const TrackerUpdate u = raw.update(b.view, proj, sun, 0.1, s, e);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(u.airlight_rgb[c], m_b[c]);
}

TEST(Tracker, AirlightHoldsWithoutASkyIgnoresAGlintAndFollowsAPersistentChange) {
  const Projection p = fisheye();
  const Projector proj(p);
  const Direction sun{0.7, 2.0};
  const Frame f = render(4.0, sun, p);
  const Frame glint = brighten_horizon(f, p, 3 * kDegree, 100.0f);
  const auto m = measured_airlight(f, proj), m_glint = measured_airlight(glint, proj);
  ASSERT_GT(luminance(m_glint), 10 * luminance(m)) << "premise: the glint moves the measurement";
  TrackerOptions o;
  TurbidityTracker tracker(response(), o);
  SkySamplerOptions s;
  TurbidityEstimateOptions e;
  TrackerUpdate u = tracker.update(f.view, proj, sun, 0.0, s, e);
  ASSERT_TRUE(u.airlight_valid);
  EXPECT_EQ(u.airlight_rgb, m);
  // A frame without a usable sky (dark): T and the airlight are held.
  std::vector<float> black(f.pixels.size(), 0.0f);
  ImageView dark = f.view;
  dark.data = black.data();
  u = tracker.update(dark, proj, sun, 0.5, s, e);
  EXPECT_FALSE(u.estimated);
  EXPECT_FALSE(u.airlight_fused);
  EXPECT_TRUE(u.airlight_valid);
  EXPECT_EQ(u.airlight_rgb, m);
  // One glint frame: not fused.
  u = tracker.update(glint.view, proj, sun, 1.0, s, e);
  EXPECT_FALSE(u.airlight_fused);
  EXPECT_EQ(u.airlight_rgb, m);
  u = tracker.update(f.view, proj, sun, 1.5, s, e);  // back to normal: fused (it equals m)
  EXPECT_TRUE(u.airlight_fused);
  EXPECT_EQ(u.airlight_rgb, m);
  // Two in a row that agree: a real change, the filter restarts at the second.
  u = tracker.update(glint.view, proj, sun, 2.0, s, e);
  EXPECT_FALSE(u.airlight_fused);
  u = tracker.update(glint.view, proj, sun, 2.5, s, e);
  EXPECT_TRUE(u.airlight_fused);
  EXPECT_EQ(u.airlight_rgb, m_glint);
}

TEST(Tracker, AirlightOptionsAreValidated) {
  TrackerOptions o;
  o.airlight_time_constant_s = -1;
  EXPECT_THROW(TurbidityTracker(response(), o), Error);
  o = TrackerOptions{};
  o.airlight_outlier_ratio = 1.0;
  EXPECT_THROW(TurbidityTracker(response(), o), Error);
  o.airlight_outlier_ratio = NAN;
  EXPECT_THROW(TurbidityTracker(response(), o), Error);
}
