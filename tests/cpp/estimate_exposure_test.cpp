// A frame exposed for something else — a bracket's shortest or longest exposure — gets a status,
// not a T: under 5 % of its sky pixels usable, or over 90 % saturated
// (core/estimate/frame_estimate.cpp). The same sky exposed for the sky gives its T.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/camera/projection.hpp"
#include "core/common/error.hpp"
#include "core/common/srgb.hpp"
#include "core/estimate/frame_estimate.hpp"
#include "core/sky/preetham.hpp"
#include "core/sky/sky_render.hpp"

namespace aerial {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kSize = 256;
constexpr double kTurbidity = 3.0;
const Direction kSun{50.0 * kDeg, 160.0 * kDeg};

struct Sky {
  Projection p;
  std::vector<float> linear;
  std::vector<float> sky_max;  // the largest channel of each pixel above the sampler's elevation
};

Sky render() {
  Sky s;
  s.p.width = s.p.height = kSize;
  s.linear.resize(kSize * kSize * 3);
  const ImageView f32{s.linear.data(),     kSize,           kSize, kSize * 12,
                      PixelFormat::RGB32F, Transfer::Linear};
  SkyRenderParams rp;
  rp.turbidity = kTurbidity;
  rp.sun = kSun;
  rp.exposure = 0.3 / (zenith_luminance_cd_per_m2(kTurbidity, kSun.zenith_rad) / 1000.0);
  render_sky(rp, s.p, f32);
  Projector pr(s.p);
  const SkySamplerOptions so;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      glm::dvec3 v;
      if (!pr.pixel_to_vector(x + 0.5, y + 0.5, &v) ||
          glm::normalize(v).z <= std::sin(so.min_elevation_rad))
        continue;
      const float* px = &s.linear[(y * kSize + x) * 3];
      s.sky_max.push_back(std::max({px[0], px[1], px[2]}));
    }
  std::sort(s.sky_max.begin(), s.sky_max.end());
  return s;
}

// The 8-bit frame of the sky at a gain (sRGB-encoded, clipped at 1).
std::vector<unsigned char> expose(const Sky& s, double gain) {
  std::vector<unsigned char> out(s.linear.size());
  for (std::size_t i = 0; i < s.linear.size(); ++i)
    out[i] = srgb_encode_u8(static_cast<float>(std::min(1.0, s.linear[i] * gain)));
  return out;
}

// The gain at which the share q of the sky's pixels has its largest channel at level or above.
double gain_for(const Sky& s, double q, double level) {
  return level / s.sky_max[static_cast<std::size_t>((1 - q) * (s.sky_max.size() - 1))];
}

std::string estimate_error(const ImageView& frame, const Projection& p, FrameEstimate* out) {
  try {
    *out = estimate_turbidity_frame(frame, Projector(p), kSun, SkySamplerOptions{},
                                    TurbidityEstimateOptions{});
    return "";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::NoData) << e.what();
    return e.what();
  }
}

TEST(EstimateExposure, AFrameMostlySaturatedGetsAStatus) {
  const Sky s = render();
  // 95 % of the sky at or above the sampler's saturation code (0.98 · 255 = 250 → linear 0.955).
  std::vector<unsigned char> u8 = expose(s, gain_for(s, 0.95, 1.0));
  const ImageView frame{u8.data(), kSize, kSize, kSize * 3, PixelFormat::RGB8, Transfer::Srgb};
  FrameEstimate fe;
  const std::string why = estimate_error(frame, s.p, &fe);
  EXPECT_NE(why.find("saturated"), std::string::npos) << "got a T of " << fe.estimate.turbidity;
  EXPECT_NE(why.find("at most 90% saturated"), std::string::npos) << why;
}

TEST(EstimateExposure, AFrameMostlyDarkGetsAStatus) {
  const Sky s = render();
  // The gain at which 3 % of the sky's pixels are usable (every channel's code in 10..245, the
  // estimator's rule for 8-bit frames), found by bisection on the gain's log; many more pixels
  // decode above the sampler's dark level (Y > 0.002, about code 7) and would be fitted.
  const SkySamplerOptions so;
  Projector pr(s.p);
  auto usable_share = [&](double gain) {
    const std::vector<unsigned char> u8 = expose(s, gain);
    long long sky = 0, usable = 0;
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        glm::dvec3 v;
        if (!pr.pixel_to_vector(x + 0.5, y + 0.5, &v) ||
            glm::normalize(v).z <= std::sin(so.min_elevation_rad))
          continue;
        const unsigned char* c = &u8[(y * kSize + x) * 3];
        ++sky;
        usable += std::min({c[0], c[1], c[2]}) >= 10 && std::max({c[0], c[1], c[2]}) <= 245;
      }
    return static_cast<double>(usable) / sky;
  };
  double lo = std::log(1e-4), hi = std::log(1.0);
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (usable_share(std::exp(mid)) < 0.03 ? lo : hi) = mid;
  }
  ASSERT_GT(usable_share(std::exp(hi)), 0.02);
  ASSERT_LT(usable_share(std::exp(hi)), 0.04);
  std::vector<unsigned char> u8 = expose(s, std::exp(hi));
  const ImageView frame{u8.data(), kSize, kSize, kSize * 3, PixelFormat::RGB8, Transfer::Srgb};
  FrameEstimate fe;
  const std::string why = estimate_error(frame, s.p, &fe);
  EXPECT_NE(why.find("at least 5% usable"), std::string::npos)
      << "got a T of " << fe.estimate.turbidity << "; " << why;
  EXPECT_EQ(why.find("sky: 0% of"), std::string::npos) << "no usable pixel at all: " << why;
}

TEST(EstimateExposure, AFloatFrameMostlyUnmeasuredGetsAStatus) {
  // A bracket frame linearised alone (aerial merge-hdr): pixels no code measured are NaN.
  Sky s = render();
  const float kThreshold = s.sky_max[static_cast<std::size_t>(0.97 * (s.sky_max.size() - 1))];
  for (std::size_t i = 0; i < s.linear.size(); i += 3)
    if (std::max({s.linear[i], s.linear[i + 1], s.linear[i + 2]}) < kThreshold)
      for (int c = 0; c < 3; ++c) s.linear[i + c] = std::numeric_limits<float>::quiet_NaN();
  const ImageView frame{s.linear.data(),     kSize,           kSize, kSize * 12,
                        PixelFormat::RGB32F, Transfer::Linear};
  FrameEstimate fe;
  const std::string why = estimate_error(frame, s.p, &fe);
  EXPECT_NE(why.find("not finite"), std::string::npos) << why;
  EXPECT_NE(why.find("at least 5% usable"), std::string::npos) << why;
}

TEST(EstimateExposure, TheSameSkyExposedForTheSkyGivesItsT) {
  const Sky s = render();
  // Half the sky saturated still leaves half of it to fit.
  std::vector<unsigned char> u8 = expose(s, gain_for(s, 0.5, 1.0));
  const ImageView frame{u8.data(), kSize, kSize, kSize * 3, PixelFormat::RGB8, Transfer::Srgb};
  FrameEstimate fe;
  EXPECT_EQ(estimate_error(frame, s.p, &fe), "");
  EXPECT_GT(fe.sampling.saturated, 0);
  EXPECT_TRUE(std::isfinite(fe.estimate.turbidity));
}

}  // namespace
}  // namespace aerial
