// End to end through every projection: a float Preetham sky rendered through a projection (tilted
// rig and Kannala–Brandt included) is estimated back through the same projection. Any mismatch
// between pixel_to_vector and the renderer's or sampler's use of it shows up as a wrong T.
// Also: sun detection says "no confidence" for an overcast (uniform) frame.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/estimate/frame_estimate.hpp"
#include "core/sky/sky_render.hpp"
#include "core/sun/sun_detect.hpp"

namespace aerial {
namespace {

constexpr double kDeg = M_PI / 180.0;
// Float frames: float32 rounding of the pixels (~6e-8 relative) moves T by ~1e-5.
constexpr double kFloatTolT = 1e-3;

TEST(EstimateProjections, FloatSkyRoundTripsThroughEveryProjection) {
  const Direction sun{35 * kDeg, 300 * kDeg};
  const double c = std::cos(0.3), s = std::sin(0.3);
  struct Case {
    const char* name;
    Projection p;
  };
  std::vector<Case> cases;
  for (int k = 0; k < 4; ++k) {
    Projection p;
    p.kind = static_cast<ProjectionKind>(k);
    p.width = 400;
    p.height = 300;
    p.north_rad = 25 * kDeg;
    p.camera_matrix = {120, 0, 200, 0, 120, 150, 0, 0, 1};
    p.distortion = {0.03, -0.005, 0.001, 0};
    cases.push_back({"upward", p});
    p.rotation = {c, 0, s, 0, 1, 0, -s, 0, c};  // tilted 0.3 rad about north
    cases.push_back({"tilted", p});
  }
  for (const Case& cs : cases) {
    std::vector<float> px(cs.p.width * cs.p.height * 3);
    const ImageView img{px.data(),       cs.p.width,          cs.p.height,
                        cs.p.width * 12, PixelFormat::RGB32F, Transfer::Linear};
    SkyRenderParams rp;
    rp.turbidity = 4.0;
    rp.sun = sun;
    rp.exposure = 0.03;
    render_sky(rp, cs.p, img);
    SkySamplerOptions so;
    TurbidityEstimateOptions eo;
    const FrameEstimate e = estimate_turbidity_frame(img, Projector(cs.p), sun, so, eo);
    EXPECT_NEAR(e.estimate.turbidity, 4.0, kFloatTolT)
        << cs.name << " kind " << static_cast<int>(cs.p.kind);
    EXPECT_EQ(e.estimate.samples_used, 100);
  }
}

TEST(SunDetect, OvercastFrameHasNoConfidence) {
  std::vector<unsigned char> px(200 * 200 * 3, 180);
  const ImageView img{px.data(), 200, 200, 600, PixelFormat::RGB8, Transfer::Srgb};
  Projection p;
  p.width = p.height = 200;
  const SunDetection d = detect_sun(img, Projector(p));
  EXPECT_LT(d.confidence, 0.05);
}

}  // namespace
}  // namespace aerial
