// Paper Table 2 (sun direction perturbed) with sun refinement on and off, and synthetic clouds
// over 30 % of the sky with robust mode auto.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/camera/projection.hpp"
#include "core/common/srgb.hpp"
#include "core/estimate/random.hpp"
#include "core/estimate/sky_sampler.hpp"
#include "core/estimate/turbidity_estimator.hpp"
#include "core/sky/perez.hpp"
#include "core/sky/preetham.hpp"
#include "core/sky/sky_render.hpp"

namespace aerial {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kSize = 768;
constexpr int kRuns = 100;
const Direction kSun{40.0 * kDeg, 135.0 * kDeg};

struct Frame {
  std::vector<float> linear;
  std::vector<unsigned char> srgb;
  ImageView f32, u8;
  Projection p;
};

// Preetham sky with the zenith at linear zenith_linear (Table 1 uses 0.3), float and 8-bit copies.
Frame render(double T, const Direction& sun, double zenith_linear = 0.3) {
  Frame fr;
  fr.p.width = fr.p.height = kSize;
  fr.linear.resize(kSize * kSize * 3);
  fr.f32 = {fr.linear.data(), kSize, kSize, kSize * 12, PixelFormat::RGB32F, Transfer::Linear};
  SkyRenderParams rp;
  rp.turbidity = T;
  rp.sun = sun;
  rp.exposure = zenith_linear / (zenith_luminance_cd_per_m2(T, sun.zenith_rad) / 1000.0);
  render_sky(rp, fr.p, fr.f32);
  return fr;
}

void encode(Frame* fr) {
  fr->srgb.resize(fr->linear.size());
  for (std::size_t i = 0; i < fr->linear.size(); ++i)
    fr->srgb[i] = srgb_encode_u8(std::min(1.0f, fr->linear[i]));
  fr->u8 = {fr->srgb.data(), kSize, kSize, kSize * 3, PixelFormat::RGB8, Transfer::Srgb};
}

// Grey-white clouds: a field of 30 random Gaussian blobs (8–20° wide), thresholded at its 70th
// percentile over the sky so that 30 % of the sky pixels are cloud; cloud linear grey 0.45–0.75.
void add_clouds(Frame* fr, std::uint64_t seed, double cover) {
  SplitMix64 rng(seed);
  struct Blob {
    glm::dvec3 c;
    double r;
  };
  std::vector<Blob> blobs;
  for (int k = 0; k < 30; ++k) {
    const double z = rng.uniform(), az = 2 * M_PI * rng.uniform();
    blobs.push_back({to_vector({std::acos(z), az}), (8 + 12 * rng.uniform()) * kDeg});
  }
  Projector pr(fr->p);
  std::vector<double> field(kSize * kSize, -1.0), sky;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      glm::dvec3 v;
      if (!pr.pixel_to_vector(x + 0.5, y + 0.5, &v) || v.z <= 0) continue;
      v = glm::normalize(v);
      double f = 0;
      for (const Blob& b : blobs) {
        const double a = std::acos(std::clamp(glm::dot(v, b.c), -1.0, 1.0)) / b.r;
        f += std::exp(-a * a);
      }
      field[y * kSize + x] = f;
      sky.push_back(f);
    }
  std::nth_element(sky.begin(), sky.begin() + sky.size() * (1 - cover), sky.end());
  const double threshold = sky[sky.size() * (1 - cover)];
  for (int i = 0; i < kSize * kSize; ++i)
    if (field[i] >= threshold) {
      const float grey = static_cast<float>(0.45 + 0.3 * std::min(1.0, field[i] - threshold));
      for (int c = 0; c < 3; ++c) fr->linear[3 * i + c] = grey;
    }
}

Direction perturb(const Direction& d, double angle, SplitMix64* rng) {
  // Rotate d by `angle` towards a random tangent direction.
  const glm::dvec3 v = to_vector(d);
  glm::dvec3 e = glm::normalize(glm::cross(v, glm::dvec3(0, 0, 1)));
  glm::dvec3 n = glm::cross(v, e);
  const double a = 2 * M_PI * rng->uniform();
  const glm::dvec3 t = std::cos(a) * e + std::sin(a) * n;
  return to_direction(std::cos(angle) * v + std::sin(angle) * t);
}

struct Stats {
  double mean, sd, mean_rel_err, mean_sun_err_rad;
};

Stats run(const ImageView& img, const Projection& p, double T, double perturb_rad, bool refine,
          RobustMode mode) {
  Projector pr(p);
  SplitMix64 rng(77);
  double sum = 0, sum2 = 0, rel = 0, sun_err = 0;
  for (int r = 0; r < kRuns; ++r) {
    const Direction sun = perturb_rad > 0 ? perturb(kSun, perturb_rad, &rng) : kSun;
    SkySamplerOptions so;
    so.seed = 1 + r;
    const auto samples = sample_sky(img, pr, sun, so);
    std::vector<glm::dvec3> v;
    std::vector<double> y, sigma;
    for (const auto& s : samples)
      v.push_back(s.direction), y.push_back(s.luminance), sigma.push_back(s.luminance_sigma);
    TurbidityEstimateOptions eo;
    eo.seed = 1 + r;
    eo.refine_sun = refine;
    eo.robust_mode = mode;
    const TurbidityEstimate e = estimate_turbidity(v, y, sun, eo, &sigma);
    sum += e.turbidity, sum2 += e.turbidity * e.turbidity;
    rel += std::fabs(e.turbidity - T) / T;
    sun_err += angle_between(e.sun, kSun);
  }
  const double mean = sum / kRuns;
  return {mean, std::sqrt(std::max(0.0, sum2 / kRuns - mean * mean)), rel / kRuns, sun_err / kRuns};
}

TEST(EstimateTable2, SunPerturbationWithRefinementBeatsThePaper) {
  Frame fr = render(2.0, kSun);
  encode(&fr);
  const double paper[3] = {0.0094, 0.0315, 0.0511};
  std::printf("Table 2 (T = 2, 8-bit fisheye, %d runs, 100 samples; mean relative error)\n", kRuns);
  std::printf("  perturbation  paper    refine off  refine on (mean T, sd, mean sun error)\n");
  for (int k = 0; k < 3; ++k) {
    const double deg = 5.0 * (k + 1);
    const Stats off = run(fr.u8, fr.p, 2.0, deg * kDeg, false, RobustMode::Off);
    const Stats on = run(fr.u8, fr.p, 2.0, deg * kDeg, true, RobustMode::Off);
    std::printf("  %4.0f deg      %5.2f %%  %6.2f %%    %6.2f %% (%.4f, %.4f, %.3f deg)\n", deg,
                100 * paper[k], 100 * off.mean_rel_err, 100 * on.mean_rel_err, on.mean, on.sd,
                on.mean_sun_err_rad / kDeg);
    EXPECT_LT(on.mean_rel_err, paper[k]) << deg << " deg";
    // The refined sun should be back near the truth (8-bit noise: a fraction of a degree).
    EXPECT_LT(on.mean_sun_err_rad, 0.5 * kDeg) << deg << " deg";
  }
}

TEST(EstimateClouds, ThirtyPercentCoverAutoMode) {
  std::printf("Clouds (30 %% of the sky, 8-bit fisheye, %d runs, 100 samples)\n", kRuns);
  std::printf("  T   auto mean  |err|/T   off mean  |err|/T\n");
  for (double T : {2.0, 5.0, 9.0}) {
    // A camera exposing for a cloudy sky keeps the clouds below clipping: zenith at 0.12, so that
    // the clear sky (up to ~6x the zenith near the sun and horizon at T = 9) stays mostly
    // unclipped.
    Frame fr = render(T, kSun, 0.12);
    add_clouds(&fr, 1000 + static_cast<int>(T), 0.30);
    encode(&fr);
    const Stats a = run(fr.u8, fr.p, T, 0, false, RobustMode::Auto);
    const Stats o = run(fr.u8, fr.p, T, 0, false, RobustMode::Off);
    std::printf("  %.0f   %7.4f   %5.2f %%   %7.4f   %5.2f %%\n", T, a.mean,
                100 * std::fabs(a.mean - T) / T, o.mean, 100 * std::fabs(o.mean - T) / T);
    EXPECT_LE(std::fabs(a.mean - T) / T, 0.03) << "T = " << T;
  }
}

}  // namespace
}  // namespace aerial
