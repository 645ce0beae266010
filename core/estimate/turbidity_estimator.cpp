#include "core/estimate/turbidity_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/common/error.hpp"
#include "core/common/validate.hpp"
#include "core/estimate/random.hpp"
#include "core/sky/perez.hpp"
#include "core/sky/preetham.hpp"

namespace aerial {
namespace {

constexpr int kRansacSubset = 4;
constexpr int kMinSamples = 3;

int outlier_count(const std::vector<double>& rho, double threshold) {
  return static_cast<int>(
      std::count_if(rho.begin(), rho.end(), [&](double r) { return !(r <= threshold); }));
}

std::vector<int> inliers_of(const std::vector<double>& rho, double threshold) {
  std::vector<int> idx;
  for (int i = 0; i < static_cast<int>(rho.size()); ++i)
    if (rho[i] <= threshold) idx.push_back(i);
  return idx;
}

double msac_score(const std::vector<double>& rho, double threshold) {
  const double t2 = threshold * threshold;
  double s = 0;
  for (double r : rho) s += std::isfinite(r) ? std::min(r * r, t2) : t2;
  return s;
}

}  // namespace

void validate_estimate_options(const TurbidityEstimateOptions& o) {
  if (o.robust_mode != RobustMode::Auto && o.robust_mode != RobustMode::Off &&
      o.robust_mode != RobustMode::Ransac)
    fail(ErrorKind::InvalidArgument, "robust_mode = ", static_cast<int>(o.robust_mode),
         ": expected 0 (auto), 1 (off) or 2 (ransac)");
  if (o.ransac_iterations < 1 || o.ransac_iterations > 100000)
    fail(ErrorKind::InvalidArgument, "ransac_iterations = ", o.ransac_iterations,
         ": must be in [1, 100000]");
  require_positive(o.ransac_threshold, "ransac_threshold");
  require_finite(o.turbidity_min, "turbidity_min");
  require_finite(o.turbidity_max, "turbidity_max");
  if (o.turbidity_min < kSkyTurbidityMin || o.turbidity_max > kSkyTurbidityMax ||
      !(o.turbidity_min < o.turbidity_max))
    fail(ErrorKind::OutOfDomain, "turbidity bounds [", o.turbidity_min, ", ", o.turbidity_max,
         "]: must satisfy ", kSkyTurbidityMin,
         " <= turbidity_min < turbidity_max <= ", kSkyTurbidityMax, " (the Preetham fit's domain)");
}

TurbidityEstimate estimate_turbidity(const std::vector<glm::dvec3>& views,
                                     const std::vector<double>& luminance, const Direction& sun,
                                     const TurbidityEstimateOptions& o,
                                     const std::vector<double>* luminance_sigma) {
  validate_estimate_options(o);
  if (luminance_sigma) {
    if (luminance_sigma->size() != luminance.size())
      fail(ErrorKind::InvalidArgument, "luminance_sigma (", luminance_sigma->size(),
           "): must have the length of luminance (", luminance.size(), ")");
    for (std::size_t i = 0; i < luminance_sigma->size(); ++i)
      if (!std::isfinite((*luminance_sigma)[i]) || !((*luminance_sigma)[i] > 0))
        fail(ErrorKind::InvalidArgument, "luminance_sigma[", i, "] = ", (*luminance_sigma)[i],
             ": must be finite and > 0");
  }
  check_above_horizon(sun, "sun");
  if (views.size() != luminance.size())
    fail(ErrorKind::InvalidArgument, "views (", views.size(), ") and luminance (", luminance.size(),
         "): must have the same length");
  for (std::size_t i = 0; i < views.size(); ++i) {
    const glm::dvec3& v = views[i];
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z) || glm::length(v) == 0)
      fail(ErrorKind::InvalidArgument, "direction[", i, "]: must be finite and non-zero");
    if (!(v.z > 0))
      fail(ErrorKind::OutOfDomain, "direction[", i,
           "]: at or below the horizon (the sky model needs zenith < 90 deg)");
    if (!std::isfinite(luminance[i]) || !(luminance[i] > 0))
      fail(ErrorKind::InvalidArgument, "luminance[", i, "] = ", luminance[i],
           ": must be finite and > 0");
  }
  const int n = static_cast<int>(views.size());
  if (n < kMinSamples)
    fail(ErrorKind::NoData, "samples = ", n, ": at least ", kMinSamples,
         " usable sky samples are needed");

  {
    // Repeated directions (a tiny frame drawn many times) carry no more information than one.
    std::vector<glm::dvec3> sorted(views);
    std::sort(sorted.begin(), sorted.end(), [](const glm::dvec3& a, const glm::dvec3& b) {
      return a.x != b.x ? a.x < b.x : a.y != b.y ? a.y < b.y : a.z < b.z;
    });
    const int distinct =
        static_cast<int>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
    if (distinct < kMinSamples)
      fail(ErrorKind::NoData, "samples: ", n, " samples but only ", distinct,
           " distinct sky directions; at least ", kMinSamples, " are needed");
  }
  const LuminanceSamples s = make_luminance_samples(views, luminance, luminance_sigma);
  TurbidityFitOptions fo;
  fo.turbidity_min = o.turbidity_min;
  fo.turbidity_max = o.turbidity_max;
  fo.refine_sun = o.refine_sun && n >= 5;

  TurbidityEstimate out;
  out.samples_used = n;
  TurbidityFit fit;
  std::vector<int> inliers;
  std::vector<double> rho;
  bool run_ransac = o.robust_mode == RobustMode::Ransac;
  if (o.robust_mode != RobustMode::Ransac) {
    fit = fit_turbidity(s, {}, sun, fo);
    relative_residuals(s, fit, &rho);
    const int outliers = outlier_count(rho, o.ransac_threshold);
    if (o.robust_mode == RobustMode::Auto) {
      run_ransac = outliers > std::max(2, n / 50) || fit.termination == FitTermination::Failure;
      if (!run_ransac) out.flags |= kEstimateRansacSkipped;
    }
    out.inliers = n - outliers;
  }
  if (run_ransac && n >= 2 * kRansacSubset) {
    // RANSAC on T only; the sun (if refined) is refined on the consensus set afterwards.
    TurbidityFitOptions so = fo;
    so.refine_sun = false;
    so.scan_points = 32;
    SplitMix64 rng(o.seed ^ 0x5EED5A4C0FFEEull);
    double best_score = std::numeric_limits<double>::infinity();
    TurbidityFit best;
    std::vector<int> subset(kRansacSubset);
    for (int it = 0; it < o.ransac_iterations; ++it) {
      for (int j = 0; j < kRansacSubset; ++j) {
        int k;
        do {
          k = static_cast<int>(rng.below(n));
        } while (std::find(subset.begin(), subset.begin() + j, k) != subset.begin() + j);
        subset[j] = k;
      }
      const TurbidityFit f = fit_turbidity(s, subset, sun, so);
      if (f.termination == FitTermination::Failure) continue;
      relative_residuals(s, f, &rho);
      const double score = msac_score(rho, o.ransac_threshold);
      if (score < best_score) best_score = score, best = f;
    }
    if (std::isfinite(best_score)) {
      TurbidityFit current = best;
      for (int round = 0; round < 2; ++round) {
        relative_residuals(s, current, &rho);
        std::vector<int> idx = inliers_of(rho, o.ransac_threshold);
        if (static_cast<int>(idx.size()) < kMinSamples) break;
        TurbidityFit refit = fit_turbidity(s, idx, sun, round == 1 ? fo : so);
        if (refit.termination == FitTermination::Failure) break;
        current = refit;
        inliers = idx;
      }
      if (!inliers.empty()) {
        fit = current;
        relative_residuals(s, fit, &rho);
        out.inliers = static_cast<int>(inliers_of(rho, o.ransac_threshold).size());
        out.robust_used = true;
        out.flags |= kEstimateRansacUsed;
      }
    }
    if (!out.robust_used && o.robust_mode == RobustMode::Ransac) {
      fit = fit_turbidity(s, {}, sun, fo);
      relative_residuals(s, fit, &rho);
      out.inliers = n - outlier_count(rho, o.ransac_threshold);
    }
  } else if (run_ransac && o.robust_mode == RobustMode::Ransac) {
    fit = fit_turbidity(s, {}, sun, fo);  // too few samples for RANSAC: plain fit
    relative_residuals(s, fit, &rho);
    out.inliers = n - outlier_count(rho, o.ransac_threshold);
  }

  out.turbidity = fit.turbidity;
  out.turbidity_sigma = fit.turbidity_sigma;
  out.termination = fit.termination;
  out.iterations = fit.iterations;
  out.initial_cost = fit.initial_cost;
  out.final_cost = fit.final_cost;
  out.sun = fit.sun;
  if (fo.refine_sun && fit.termination != FitTermination::Failure) out.flags |= kEstimateSunRefined;
  if (fit.at_bound) out.flags |= kEstimateAtBound;
  return out;
}

}  // namespace aerial
