// Skies seen through a camera: the response exponent fitted with T, the honest σ_T of a sky with
// correlated error, and the flags that keep a wrong geometry or an undetermined T from reading as
// a good fit (not separable, near a bound, another sun).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/estimate/random.hpp"
#include "core/estimate/turbidity_estimator.hpp"
#include "core/estimate/turbidity_fit.hpp"
#include "core/sky/preetham.hpp"

namespace aerial {
namespace {

constexpr double kDeg = M_PI / 180.0;
const Direction kSun{40 * kDeg, 135 * kDeg};

// n directions above 5° elevation (within max_zenith of the zenith) and farther than 5° from the
// sun, with luminance (42·Y/Y_ref)^p·(1 + noise·u), u uniform in [−1, 1].
void camera_samples(double T, double p, int n, std::uint64_t seed, std::vector<glm::dvec3>* v,
                    std::vector<double>* y, double noise = 0, double max_zenith = 85 * kDeg,
                    const Direction& sun = kSun) {
  SplitMix64 rng(seed);
  v->clear(), y->clear();
  const Direction ref{0, 0};
  const double c_min = std::cos(max_zenith);
  while (static_cast<int>(v->size()) < n) {
    const Direction d{std::acos(c_min + (1 - c_min) * rng.uniform()), 2 * M_PI * rng.uniform()};
    if (angle_between(d, sun) < 5 * kDeg) continue;
    v->push_back(to_vector(d));
    const double Y = 42.0 * luminance_ratio(T, sun, d, ref);
    y->push_back(std::pow(Y, p) * (1 + noise * (2 * rng.uniform() - 1)));
  }
}

TurbidityEstimateOptions fitting_response() {
  TurbidityEstimateOptions o;
  o.response_mode = ResponseMode::FitExponent;
  return o;
}

TEST(CameraResponse, ExponentAndTurbidityRecoveredTogether) {
  // Noise-free samples through a power-law response: p and T are both recovered to LM's
  // parameter tolerance (1e-10 relative), over the exponents of real cameras and the domain.
  for (double p : {0.45, 1.0, 2.2}) {
    for (double T : {2.0, 4.0, 9.0}) {
      std::vector<glm::dvec3> v;
      std::vector<double> y;
      camera_samples(T, p, 200, 7, &v, &y);
      const TurbidityEstimate e = estimate_turbidity(v, y, kSun, fitting_response());
      EXPECT_NEAR(e.turbidity, T, 1e-6) << "p = " << p << ", T = " << T;
      EXPECT_NEAR(e.response_exponent, p, 1e-6) << "p = " << p << ", T = " << T;
      EXPECT_TRUE(e.flags & kEstimateResponseFitted);
      EXPECT_FALSE(e.flags & kEstimatePoorFit) << "flags 0x" << std::hex << e.flags;
    }
  }
}

TEST(CameraResponse, AWrongHeldExponentCostsThePrecision) {
  // The same sky with p = 2.2 read as linear: the model cannot follow it, the residual grows
  // tenfold and σ_T with it (the fit knows it is poor); fitting p restores both.
  std::vector<glm::dvec3> v;
  std::vector<double> y;
  camera_samples(4.0, 2.2, 200, 7, &v, &y, 0.01);
  TurbidityEstimateOptions held;
  held.response_mode = ResponseMode::Held;
  const TurbidityEstimate wrong = estimate_turbidity(v, y, kSun, held);
  const TurbidityEstimate fitted = estimate_turbidity(v, y, kSun, fitting_response());
  EXPECT_GT(wrong.residual_rms, 10 * fitted.residual_rms);
  EXPECT_GT(wrong.turbidity_sigma, 10 * fitted.turbidity_sigma);
  EXPECT_NEAR(fitted.turbidity, 4.0, 3 * fitted.turbidity_sigma);
  // Held at the right value, it is exact again (noise-free samples).
  camera_samples(4.0, 2.2, 200, 7, &v, &y);
  held.response_exponent = 2.2;
  EXPECT_NEAR(estimate_turbidity(v, y, kSun, held).turbidity, 4.0, 1e-6);
}

TEST(CameraResponse, SigmaOfTheExponentMatchesItsScatter) {
  // ±1 % noise: σ_p from the covariance agrees with the run-to-run spread of p within a factor
  // of 1.5 (100 runs estimate a standard deviation to ~7 %).
  double sum = 0, sum2 = 0, sigma = 0;
  const int runs = 100;
  for (int r = 0; r < runs; ++r) {
    std::vector<glm::dvec3> v;
    std::vector<double> y;
    camera_samples(5.0, 0.5, 100, 100 + r, &v, &y, 0.01);
    TurbidityEstimateOptions o = fitting_response();
    o.robust_mode = RobustMode::Off;
    const TurbidityEstimate e = estimate_turbidity(v, y, kSun, o);
    sum += e.response_exponent, sum2 += e.response_exponent * e.response_exponent;
    sigma += e.response_exponent_sigma;
  }
  const double mean = sum / runs, sd = std::sqrt(sum2 / runs - mean * mean);
  sigma /= runs;
  EXPECT_GT(sigma, sd / 1.5);
  EXPECT_LT(sigma, sd * 1.5);
}

TEST(CameraResponse, ASmallPatchOfSkyIsNotSeparable) {
  // Within 12° of the zenith, far from the sun, the sky's shape barely changes with T: what T
  // would change, p can mimic. The fit must say so rather than report a T.
  std::vector<glm::dvec3> v;
  std::vector<double> y;
  camera_samples(4.0, 0.5, 200, 11, &v, &y, 0.01, 12 * kDeg);
  const TurbidityEstimate e = estimate_turbidity(v, y, kSun, fitting_response());
  EXPECT_TRUE(e.flags & kEstimateNotSeparable)
      << "corr " << e.turbidity_response_correlation << " T " << e.turbidity;
  EXPECT_TRUE(e.flags & kEstimatePoorFit);
  // The whole sky of the same camera separates them.
  camera_samples(4.0, 0.5, 200, 11, &v, &y, 0.01);
  const TurbidityEstimate whole = estimate_turbidity(v, y, kSun, fitting_response());
  EXPECT_FALSE(whole.flags & kEstimateNotSeparable)
      << "corr " << whole.turbidity_response_correlation;
  EXPECT_LT(std::fabs(whole.turbidity_response_correlation), kResponseSeparableCorrelation);
}

TEST(CameraResponse, CorrelatedSkyErrorWidensSigma) {
  // A real sky misses the model by a smooth pattern across it (haze layers, thin cirrus): here a
  // random tilt exp(a·x + b·y), a, b ~ ±0.15, over the samples. Across such skies T scatters far
  // more than the curvature σ (which assumes independent residuals) says; the sector jackknife
  // must cover the scatter. Factor 2: 40 skies estimate a standard deviation to ~11 %, and a
  // jackknife over 16 sectors is itself uncertain to ~18 %.
  const int skies = 40;
  double sum = 0, sum2 = 0, sigma = 0, sigma_fit = 0;
  SplitMix64 rng(99);
  for (int k = 0; k < skies; ++k) {
    std::vector<glm::dvec3> v;
    std::vector<double> y;
    camera_samples(4.0, 1.0, 200, 300 + k, &v, &y, 0.005);
    // Three plane waves over the sphere, wavelength ≈ 90°, random directions and phases, each of
    // amplitude 0.05 in log luminance: patches of haze a few tens of degrees across.
    glm::dvec3 wave[3];
    double phase[3];
    for (int w = 0; w < 3; ++w) {
      const Direction d{std::acos(2 * rng.uniform() - 1), 2 * M_PI * rng.uniform()};
      wave[w] = 4.0 * to_vector(d);
      phase[w] = 2 * M_PI * rng.uniform();
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      double e = 0;
      for (int w = 0; w < 3; ++w) e += 0.05 * std::cos(glm::dot(wave[w], v[i]) + phase[w]);
      y[i] *= std::exp(e);
    }
    TurbidityEstimateOptions o;
    o.robust_mode = RobustMode::Off;
    const TurbidityEstimate e = estimate_turbidity(v, y, kSun, o);
    sum += e.turbidity, sum2 += e.turbidity * e.turbidity;
    sigma += e.turbidity_sigma, sigma_fit += e.turbidity_sigma_fit;
  }
  const double mean = sum / skies, sd = std::sqrt(sum2 / skies - mean * mean);
  sigma /= skies, sigma_fit /= skies;
  EXPECT_LT(sigma_fit, sd / 2) << "the curvature σ alone should be far too small here";
  EXPECT_GT(sigma, sd / 2);
  EXPECT_LT(sigma, sd * 2);
}

TEST(CameraResponse, TurbidityWithinOneSigmaOfABoundIsFlagged) {
  // A T = 4 sky with ±5 % noise fitted again with its lower bound half a σ below the T found: the
  // sky does not decide T inside that range.
  std::vector<glm::dvec3> v;
  std::vector<double> y;
  camera_samples(4.0, 1.0, 60, 5, &v, &y, 0.05);
  TurbidityEstimateOptions o;
  o.robust_mode = RobustMode::Off;
  const TurbidityEstimate free = estimate_turbidity(v, y, kSun, o);
  o.turbidity_min = free.turbidity - 0.5 * free.turbidity_sigma;
  const TurbidityEstimate e = estimate_turbidity(v, y, kSun, o);
  ASSERT_FALSE(e.flags & kEstimateAtBound) << "T " << e.turbidity;
  ASSERT_LT(e.turbidity - e.turbidity_sigma, o.turbidity_min) << "sigma " << e.turbidity_sigma;
  EXPECT_TRUE(e.flags & kEstimateNearBound);
  EXPECT_TRUE(e.flags & kEstimatePoorFit);
  // With the model's own bounds, far away, it is not.
  o.turbidity_min = 0;
  EXPECT_FALSE(estimate_turbidity(v, y, kSun, o).flags & kEstimateNearBound);
}

TEST(CameraResponse, ASunGivenHalfTheSkyAwayIsFlagged) {
  // A T = 3 sky with the sun given at azimuth 315° instead of 135° (a fisheye turned north for
  // south) fits some T with a residual far above its noise; the whole-sky check finds the sun
  // that explains it and flags the result, with the response held (a linear frame) or fitted.
  std::vector<glm::dvec3> v;
  std::vector<double> y;
  camera_samples(3.0, 1.0, 200, 21, &v, &y, 0.01);
  const Direction wrong{40 * kDeg, 315 * kDeg};
  for (ResponseMode mode : {ResponseMode::Held, ResponseMode::FitExponent}) {
    TurbidityEstimateOptions o;
    o.response_mode = mode;
    const TurbidityEstimate e = estimate_turbidity(v, y, wrong, o);
    EXPECT_TRUE(e.flags & kEstimatePoorFit) << "mode " << static_cast<int>(mode);
    if (mode == ResponseMode::Held) {
      EXPECT_TRUE(e.flags & kEstimateSunMismatch) << "ratio " << e.sun_mismatch_cost_ratio;
      EXPECT_LT(e.sun_mismatch_cost_ratio, kSunMismatchCostRatio);
    }
    // The right sun is not flagged.
    const TurbidityEstimate right = estimate_turbidity(v, y, kSun, o);
    EXPECT_FALSE(right.flags & kEstimatePoorFit) << "flags 0x" << std::hex << right.flags;
    EXPECT_NEAR(right.turbidity, 3.0, 0.05);
  }
}

}  // namespace
}  // namespace aerial
