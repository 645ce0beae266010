// Paper Table 1, reproduced and beaten: Preetham skies at T = 2, 5, 7, 9 rendered to an upward
// fisheye frame, turbidity estimated 100 times with 100 random samples each (seeds 1..100).
// Bounds: 8-bit sRGB |mean − T| ≤ 0.02 and σ ≤ 0.03; float ≤ 0.002 for both.
// Why they hold: on float frames the only error is float32 rounding (~1e-7 relative) so the fit is
// exact to ~1e-4 in T; on 8-bit frames quantisation leaves ~0.3 % relative noise per sample, and
// the fitted scale k (instead of one noisy reference pixel) keeps σ_T small.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/camera/projection.hpp"
#include "core/estimate/sky_sampler.hpp"
#include "core/estimate/turbidity_estimator.hpp"
#include "core/sky/preetham.hpp"
#include "core/sky/sky_render.hpp"

namespace aerial {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kSize = 1024;
constexpr int kRuns = 100;
constexpr int kSamples = 100;
const Direction kSun{40.0 * kDeg, 135.0 * kDeg};
constexpr double kZenithLinear = 0.3;

struct Stats {
  double mean, sd;
};

Stats run_table(double T, bool eight_bit) {
  Projection p;
  p.width = p.height = kSize;
  std::vector<unsigned char> buf8;
  std::vector<float> buff;
  ImageView img;
  img.width = img.height = kSize;
  if (eight_bit) {
    buf8.resize(kSize * kSize * 3);
    img.data = buf8.data(), img.stride_bytes = kSize * 3, img.format = PixelFormat::RGB8;
    img.transfer = Transfer::Srgb;
  } else {
    buff.resize(kSize * kSize * 3);
    img.data = buff.data(), img.stride_bytes = kSize * 12, img.format = PixelFormat::RGB32F;
    img.transfer = Transfer::Linear;
  }
  SkyRenderParams rp;
  rp.turbidity = T;
  rp.sun = kSun;
  // Auto exposure: the zenith at linear 0.3 (an 8-bit camera would meter the sky like this;
  // a fixed exposure saturates most of the T = 9 sky, whose zenith is 5x brighter than T = 2).
  rp.exposure = kZenithLinear / (zenith_luminance_cd_per_m2(T, kSun.zenith_rad) / 1000.0);
  render_sky(rp, p, img);
  Projector proj(p);
  double sum = 0, sum2 = 0;
  for (int run = 0; run < kRuns; ++run) {
    SkySamplerOptions so;
    so.sample_count = kSamples;
    so.seed = 1 + run;
    auto samples = sample_sky(img, proj, kSun, so);
    std::vector<glm::dvec3> v;
    std::vector<double> y, sigma;
    for (auto& s : samples)
      v.push_back(s.direction), y.push_back(s.luminance), sigma.push_back(s.luminance_sigma);
    TurbidityEstimateOptions eo;
    eo.seed = 1 + run;
    const TurbidityEstimate e = estimate_turbidity(v, y, kSun, eo, &sigma);
    EXPECT_EQ(e.termination, FitTermination::Converged);
    sum += e.turbidity;
    sum2 += e.turbidity * e.turbidity;
  }
  const double mean = sum / kRuns;
  return {mean, std::sqrt(std::max(0.0, sum2 / kRuns - mean * mean))};
}

TEST(EstimateTable1, BeatsThePaper) {
  struct Row {
    double T, paper_mean, paper_sd;
  };
  const Row rows[] = {{2, 2.011791, 0.004660},
                      {5, 4.992700, 0.055292},
                      {7, 7.138090, 0.062630},
                      {9, 9.099154, 0.089461}};
  std::printf("Table 1 (fisheye %dx%d, sun zenith 40 deg azimuth 135 deg, %d samples, %d runs)\n",
              kSize, kSize, kSamples, kRuns);
  std::printf("  T    paper mean  paper sd | 8-bit mean  8-bit sd | float mean  float sd\n");
  for (const Row& r : rows) {
    const Stats s8 = run_table(r.T, true);
    const Stats sf = run_table(r.T, false);
    std::printf("  %.0f   %9.6f  %8.6f | %9.6f  %8.6f | %9.6f  %8.6f\n", r.T, r.paper_mean,
                r.paper_sd, s8.mean, s8.sd, sf.mean, sf.sd);
    EXPECT_LE(std::fabs(s8.mean - r.T), 0.02) << "T = " << r.T;
    EXPECT_LE(s8.sd, 0.03) << "T = " << r.T;
    EXPECT_LE(std::fabs(sf.mean - r.T), 0.002) << "T = " << r.T;
    EXPECT_LE(sf.sd, 0.002) << "T = " << r.T;
  }
}

}  // namespace
}  // namespace aerial
