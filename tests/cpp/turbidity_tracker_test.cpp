// The video tracker: filtering, skipping unchanged skies, LUT rebuilds only when Γ moves.
#include "core/estimate/turbidity_tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/common/error.hpp"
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
  }
  EXPECT_EQ(skipping.estimates(), 2);  // the first frame and the step
  EXPECT_EQ(estimating.estimates(), 12);
  EXPECT_NEAR(u1.turbidity, 5.0, 0.01);  // converged after the step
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
