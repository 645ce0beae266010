// The Eq. 9 fit on model data: exact recovery over the whole domain (the coarse scan picks the
// basin of the non-convex Err(T)), σ_T, the bound flag, auto-RANSAC decisions, determinism.
#include "core/estimate/turbidity_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/common/error.hpp"
#include "core/estimate/random.hpp"
#include "core/estimate/turbidity_estimator.hpp"
#include "core/sky/preetham.hpp"

namespace aerial {
namespace {

constexpr double kDeg = M_PI / 180.0;
const Direction kSun{55 * kDeg, 250 * kDeg};

void model_samples(double T, int n, std::uint64_t seed, std::vector<glm::dvec3>* v,
                   std::vector<double>* y, double noise = 0) {
  SplitMix64 rng(seed);
  v->clear(), y->clear();
  const Direction ref{0, 0};
  while (static_cast<int>(v->size()) < n) {
    const Direction d{std::acos(0.09 + 0.91 * rng.uniform()), 2 * M_PI * rng.uniform()};
    if (angle_between(d, kSun) < 5 * kDeg) continue;
    v->push_back(to_vector(d));
    y->push_back(42.0 * luminance_ratio(T, kSun, d, ref) * (1 + noise * (2 * rng.uniform() - 1)));
  }
}

TEST(TurbidityFit, RecoversModelTurbidityOverTheDomain) {
  for (double T : {1.7, 1.9, 2.5, 4.0, 6.0, 9.0, 12.0, 16.0, 20.0, 25.0}) {
    std::vector<glm::dvec3> v;
    std::vector<double> y;
    model_samples(T, 100, 3, &v, &y);
    TurbidityEstimateOptions o;
    const TurbidityEstimate e = estimate_turbidity(v, y, kSun, o);
    // Noise-free model data: LM's parameter tolerance (1e-10 relative) bounds the error.
    EXPECT_NEAR(e.turbidity, T, 1e-6) << "T = " << T;
    EXPECT_EQ(e.termination, FitTermination::Converged);
    // Samples within circumsolar_rad (10°) of the sun are not fitted; all the others are inliers.
    EXPECT_EQ(e.samples_used, 100);
    EXPECT_LT(e.circumsolar_excluded, 10);
    EXPECT_EQ(e.inliers, e.samples_used - e.circumsolar_excluded);
    EXPECT_TRUE(e.flags & kEstimateRansacSkipped);
  }
}

TEST(TurbidityFit, SigmaMatchesTheScatterOfNoisyFits) {
  // ±1 % uniform noise: σ_T from the Jacobian should agree with the run-to-run spread within a
  // factor of 1.5 (100 runs estimate a standard deviation to ~7 %).
  double sum = 0, sum2 = 0, sigma = 0;
  const int runs = 100;
  for (int r = 0; r < runs; ++r) {
    std::vector<glm::dvec3> v;
    std::vector<double> y;
    model_samples(5.0, 100, 100 + r, &v, &y, 0.01);
    TurbidityEstimateOptions o;
    o.robust_mode = RobustMode::Off;
    const TurbidityEstimate e = estimate_turbidity(v, y, kSun, o);
    sum += e.turbidity, sum2 += e.turbidity * e.turbidity, sigma += e.turbidity_sigma;
  }
  const double mean = sum / runs, sd = std::sqrt(sum2 / runs - mean * mean);
  sigma /= runs;
  EXPECT_GT(sigma, sd / 1.5);
  EXPECT_LT(sigma, sd * 1.5);
}

TEST(TurbidityFit, BoundsAndOutliers) {
  std::vector<glm::dvec3> v;
  std::vector<double> y;
  model_samples(1.7, 100, 5, &v, &y);
  TurbidityEstimateOptions o;
  o.turbidity_min = 2.5;
  const TurbidityEstimate e = estimate_turbidity(v, y, kSun, o);
  EXPECT_DOUBLE_EQ(e.turbidity, 2.5);
  EXPECT_TRUE(e.flags & kEstimateAtBound);

  model_samples(3.0, 100, 6, &v, &y);
  for (int i = 0; i < 25; ++i) y[i * 4] *= 1.8;  // 25 % bright outliers
  TurbidityEstimateOptions a;
  const TurbidityEstimate r = estimate_turbidity(v, y, kSun, a);
  EXPECT_TRUE(r.robust_used);
  EXPECT_TRUE(r.flags & kEstimateRansacUsed);
  EXPECT_NEAR(r.turbidity, 3.0, 1e-6);
  // The 25 outliers are rejected, every other fitted sample kept.
  int bright_fitted = 0;
  for (int i = 0; i < 25; ++i)
    if (angle_between(to_direction(v[i * 4]), kSun) >= o.circumsolar_rad) ++bright_fitted;
  EXPECT_EQ(r.inliers, r.samples_used - r.circumsolar_excluded - bright_fitted);
  const TurbidityEstimate r2 = estimate_turbidity(v, y, kSun, a);
  EXPECT_EQ(r.turbidity, r2.turbidity);  // deterministic for a seed
}

TEST(TurbidityFit, RejectsBadInput) {
  std::vector<glm::dvec3> v;
  std::vector<double> y;
  model_samples(3.0, 10, 7, &v, &y);
  TurbidityEstimateOptions o;
  EXPECT_THROW(estimate_turbidity(v, y, {95 * kDeg, 0}, o), Error);  // sun below the horizon
  EXPECT_THROW(estimate_turbidity({}, {}, kSun, o), Error);          // N = 0
  y[2] = -1;
  EXPECT_THROW(estimate_turbidity(v, y, kSun, o), Error);
  model_samples(3.0, 10, 7, &v, &y);
  o.turbidity_min = 1.0;  // outside the model's domain
  EXPECT_THROW(estimate_turbidity(v, y, kSun, o), Error);
  o.turbidity_min = 1.7;
  std::vector<glm::dvec3> same(10, v[0]);
  try {
    estimate_turbidity(same, y, kSun, o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::NoData);
  }
}

}  // namespace
}  // namespace aerial
