#include "core/estimate/turbidity_estimator.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/common/error.hpp"
#include "core/common/validate.hpp"
#include "core/estimate/attenuation_turbidity.hpp"
#include "core/estimate/random.hpp"
#include "core/sky/perez.hpp"
#include "core/sky/preetham.hpp"

namespace aerial {
namespace {

// RANSAC subsets: the unknowns (T, a, and p when fitted) and two spare samples against degenerate
// fits.
constexpr int kRansacSubsetSpare = 2;
constexpr int kMinSamples = 3;
constexpr double kMedianChi2OneDof = 0.45493642311957;  // median of χ²₁
constexpr double kOutlierSigmas = 3.0;
constexpr int kConsensusRounds = 8;
// A model error below 0.1 % of luminance (a float render's rounding) is far below what either sky
// model fits a real sky to (10–20 %): no other sun or sky sector can change T through it.
constexpr double kNegligibleModelSigma = 1e-3;
constexpr double kSunSearchStepRad = 5.0 * kDegree;
constexpr int kSunSearchScanPoints = 12;

double noise_log(const LuminanceSamples& s, int i) {
  return s.sigma_log.empty() ? 0.0 : s.sigma_log[i];
}

// σ_model: the smallest σ ≥ 0 with median_i r_i²/(σ_log,i² + σ²) ≤ median of χ²₁, to 0.1 %
// (bisection; the median is non-increasing in σ). √(median r² / 0.455) is an upper bound (it
// solves the equation with every σ_log,i = 0), and the exact answer when the noise is unknown.
// Samples of `index` (all if empty).
double model_sigma(const LuminanceSamples& s, const std::vector<double>& r,
                   const std::vector<int>& index) {
  const int n = index.empty() ? s.size() : static_cast<int>(index.size());
  if (n == 0) return 0;
  std::vector<double> q(n);
  auto median_ratio = [&](double sigma) {
    for (int j = 0; j < n; ++j) {
      const int i = index.empty() ? j : index[j];
      const double v = noise_log(s, i) * noise_log(s, i) + sigma * sigma;
      q[j] = v > 0 ? r[i] * r[i] / v : (r[i] == 0 ? 0.0 : std::numeric_limits<double>::infinity());
    }
    std::nth_element(q.begin(), q.begin() + n / 2, q.end());
    return q[n / 2];
  };
  for (int j = 0; j < n; ++j) {
    const int i = index.empty() ? j : index[j];
    q[j] = r[i] * r[i];
  }
  std::nth_element(q.begin(), q.begin() + n / 2, q.end());
  const double upper = std::sqrt(q[n / 2] / kMedianChi2OneDof);
  if (s.sigma_log.empty() || upper == 0) return upper;
  if (median_ratio(0.0) <= kMedianChi2OneDof) return 0.0;
  double lo = 0, hi = upper;
  while (hi - lo > 1e-3 * hi) {
    const double mid = 0.5 * (lo + hi);
    (median_ratio(mid) > kMedianChi2OneDof ? lo : hi) = mid;
  }
  return hi;
}

double median_noise(const LuminanceSamples& s) {
  if (s.sigma_log.empty()) return 0;
  std::vector<double> v(s.sigma_log);
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double outlier_threshold(const LuminanceSamples& s, int i, double sigma_model, double floor) {
  const double n = noise_log(s, i);
  return std::max(floor, kOutlierSigmas * std::sqrt(n * n + sigma_model * sigma_model));
}

std::vector<int> inliers_of(const LuminanceSamples& s, const std::vector<double>& r,
                            double sigma_model, double floor) {
  std::vector<int> idx;
  for (int i = 0; i < s.size(); ++i)
    if (std::fabs(r[i]) <= outlier_threshold(s, i, sigma_model, floor)) idx.push_back(i);
  return idx;
}

// Weights 1/√(σ_log,i² + σ_model²), mean 1 (uniform when the input's noise is unknown).
void set_weights(LuminanceSamples* s, double sigma_model) {
  if (s->sigma_log.empty()) return;
  const int n = s->size();
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double v = s->sigma_log[i] * s->sigma_log[i] + sigma_model * sigma_model;
    sum += (s->w[i] = 1.0 / std::sqrt(std::max(v, 1e-300)));
  }
  for (int i = 0; i < n; ++i) s->w[i] *= n / sum;
}

// Least median of squares score of a hypothesis: median of r_i²/σ_log,i² (r_i² when unknown).
double lmeds_score(const LuminanceSamples& s, const std::vector<double>& r) {
  std::vector<double> q(s.size());
  for (int i = 0; i < s.size(); ++i) {
    const double n = noise_log(s, i);
    q[i] = std::isfinite(r[i]) ? r[i] * r[i] / (n > 0 ? n * n : 1.0)
                               : std::numeric_limits<double>::infinity();
  }
  std::nth_element(q.begin(), q.begin() + q.size() / 2, q.end());
  return q[q.size() / 2];
}

// Coarse search of the sun around the given one (step 1 of the header): a grid of kSunSearchStepRad
// over the cap of radius sun_search_rad, in zenith and in arc along the azimuth.
Direction search_sun(const LuminanceSamples& s, const Direction& sun, const TurbidityFitOptions& fo,
                     const TurbidityEstimateOptions& o) {
  Direction best = sun;
  double best_cost = scan_mean_cost(s, sun, fo, o.circumsolar_rad, kSunSearchScanPoints);
  if (!o.refine_sun_zenith) {
    const double step = kSunSearchStepRad / 2;
    const double arc_scale = std::max(std::sin(sun.zenith_rad), std::sin(step));
    const int steps = static_cast<int>(std::floor(o.sun_search_rad / step + 1e-9));
    for (int j = -steps; j <= steps; ++j) {
      if (j == 0) continue;
      const Direction d{sun.zenith_rad, sun.azimuth_rad + j * step / arc_scale};
      const double c = scan_mean_cost(s, d, fo, o.circumsolar_rad, kSunSearchScanPoints);
      if (c < best_cost) best_cost = c, best = d;
    }
    return best;
  }
  const int steps = static_cast<int>(std::floor(o.sun_search_rad / kSunSearchStepRad + 1e-9));
  for (int i = -steps; i <= steps; ++i)
    for (int j = -steps; j <= steps; ++j) {
      if ((i == 0 && j == 0) || i * i + j * j > steps * steps) continue;
      const double zenith = sun.zenith_rad + i * kSunSearchStepRad;
      if (zenith < 0 || zenith >= M_PI / 2) continue;
      const double arc_scale = std::max(std::sin(zenith), std::sin(kSunSearchStepRad));
      const Direction d{zenith, sun.azimuth_rad + j * kSunSearchStepRad / arc_scale};
      const double c = scan_mean_cost(s, d, fo, o.circumsolar_rad, kSunSearchScanPoints);
      if (c < best_cost) best_cost = c, best = d;
    }
  return best;
}

// Steps 2–4 of the header for one sun: circumsolar exclusion, clean fit, σ_model, RANSAC.
struct Pass {
  TurbidityFit fit;
  LuminanceSamples s;     // the fitted samples (weights as last used)
  std::vector<double> r;  // their log residuals under fit
  std::vector<int> inliers;
  double sigma_m = 0;
  int circumsolar_excluded = 0;
  bool robust_used = false;
  std::uint32_t flags = 0;
  std::vector<int> keep;  // indices into all
};

Pass robust_fit(const LuminanceSamples& all, const Direction& sun0, TurbidityFitOptions fo,
                const TurbidityEstimateOptions& o, bool exclude_circumsolar,
                const TurbidityFit* clean = nullptr) {
  Pass out;
  const int n_all = all.size();
  {
    const glm::dvec3 s0 = to_vector(sun0);
    const double cos_cs = std::cos(o.circumsolar_rad);
    for (int i = 0; i < n_all; ++i)
      if (!exclude_circumsolar || glm::dot(all.view[i], s0) < cos_cs) out.keep.push_back(i);
  }
  out.circumsolar_excluded = n_all - static_cast<int>(out.keep.size());
  const int n = static_cast<int>(out.keep.size());
  if (n < kMinSamples)
    fail(ErrorKind::NoData, "samples: ", n_all, " samples but only ", n, " farther than ",
         o.circumsolar_rad / kDegree, " deg from the sun (circumsolar_rad); at least ", kMinSamples,
         " are needed");
  LuminanceSamples s = subset_samples(all, out.keep);
  fo.refine_sun = fo.refine_sun && n >= 5;
  TurbidityFit fit;
  std::vector<double> r;
  double sigma_m = 0;
  std::vector<int> inliers;
  // Step 3: clean fit, σ_model, reweighted fit.
  bool run_ransac = o.robust_mode == RobustMode::Ransac;
  if (o.robust_mode != RobustMode::Ransac) {
    fit = clean ? *clean : fit_turbidity(s, {}, sun0, fo);
    if (fit.termination != FitTermination::Failure) {
      log_residuals(s, fit, fo, &r);
      sigma_m = model_sigma(s, r, {});
      // Reweight only when the model error is significant against the input's noise (above the
      // median σ_log): on a model sky σ_model is a fluctuation of the noise and the quantisation
      // weights are already right.
      if (sigma_m > median_noise(s) && !s.sigma_log.empty()) {
        set_weights(&s, sigma_m);
        TurbidityFitOptions again = fo;
        again.start_turbidity = fit.turbidity;  // the same basin, other weights
        const TurbidityFit refit = fit_turbidity(s, {}, sun0, again);
        if (refit.termination != FitTermination::Failure) {
          fit = refit;
          log_residuals(s, fit, fo, &r);
        }
      }
      inliers = inliers_of(s, r, sigma_m, o.ransac_threshold);
    }
    // The decision ignores σ_model: a contaminated clean fit inflates it (25 % clouds 1.8× bright
    // give σ_model ≈ 0.2, hiding them), so outliers are judged against the input's own noise and
    // the threshold floor. A real sky's 10–20 % misfit therefore always runs RANSAC, whose
    // least-median scoring then finds σ_model from the consensus.
    const int outliers =
        fit.termination == FitTermination::Failure
            ? n
            : n - static_cast<int>(inliers_of(s, r, 0.0, o.ransac_threshold).size());
    if (o.robust_mode == RobustMode::Auto) {
      run_ransac = outliers > std::max(2, n / 50) || fit.termination == FitTermination::Failure;
      if (!run_ransac) out.flags |= kEstimateRansacSkipped;
    }
  }

  // Step 4: RANSAC with least-median-of-squares scoring.
  const int kRansacSubset = (fo.fit_response_exponent ? 3 : 2) + kRansacSubsetSpare;
  if (run_ransac && n >= 2 * kRansacSubset) {
    TurbidityFitOptions so = fo;
    so.refine_sun = false;
    so.max_starts = 1;  // a hypothesis from 4 samples: its best basin, nothing more
    LuminanceSamples sr = s;
    set_weights(&sr, 0.0);  // hypotheses are scored against the input's own noise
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
      const TurbidityFit f = fit_turbidity(sr, subset, sun0, so);
      if (f.termination == FitTermination::Failure) continue;
      log_residuals(sr, f, so, &r);
      const double score = lmeds_score(sr, r);
      if (score < best_score) best_score = score, best = f;
    }
    if (std::isfinite(best_score)) {
      TurbidityFit current = best;
      double sigma_h = 0;
      std::vector<int> chosen;
      // Consensus refits until the inlier set is stable (at most kConsensusRounds), then one
      // with the sun refined when asked.
      bool final_round = false;
      for (int round = 0; round < kConsensusRounds; ++round) {
        log_residuals(sr, current, so, &r);
        sigma_h = model_sigma(sr, r, {});
        std::vector<int> idx = inliers_of(sr, r, sigma_h, o.ransac_threshold);
        if (static_cast<int>(idx.size()) < kMinSamples) break;
        final_round = final_round || idx == chosen || round == kConsensusRounds - 1;
        LuminanceSamples weighted = sr;
        set_weights(&weighted, sigma_h);
        TurbidityFitOptions ro = final_round ? fo : so;
        // The first consensus refit scans for its basin, with LM from every local minimum of the
        // scan (the right basin can be narrower than the grid step: a Preetham fit of a
        // Hosek–Wilkie T = 2 sky has its best grid point in the far basin at T ≈ 19): a hypothesis
        // from 4 samples can sit in a wrong basin and still win the median score. Later refits
        // stay in the basin found.
        ro.start_turbidity = round == 0 ? 0.0 : current.turbidity;
        ro.max_starts = fo.max_starts;
        TurbidityFit refit = fit_turbidity(weighted, idx, sun0, ro);
        if (refit.termination == FitTermination::Failure) break;
        current = refit;
        chosen = idx;
        if (final_round) break;
      }
      if (!chosen.empty()) {
        fit = current;
        log_residuals(sr, fit, fo, &r);
        sigma_m = model_sigma(sr, r, chosen);
        inliers = inliers_of(sr, r, sigma_m, o.ransac_threshold);
        s = sr;
        out.robust_used = true;
        out.flags |= kEstimateRansacUsed;
      }
    }
  }
  if (o.robust_mode == RobustMode::Ransac && !out.robust_used) {
    fit = fit_turbidity(s, {}, sun0, fo);  // too few samples or no hypothesis: plain fit
    if (fit.termination != FitTermination::Failure) {
      log_residuals(s, fit, fo, &r);
      sigma_m = model_sigma(s, r, {});
      inliers = inliers_of(s, r, sigma_m, o.ransac_threshold);
    }
  }
  out.fit = fit;
  out.s = std::move(s);
  out.r = std::move(r);
  out.inliers = std::move(inliers);
  out.sigma_m = sigma_m;
  return out;
}

// Sector of a sample for the jackknife: kJackknifeAzimuths azimuth sectors (about the zenith) times
// two zenith bands split at 45°: each a contiguous part of the sky, so that a cloud, a haze layer
// or a vignetted rim falls mostly into few of them.
constexpr int kJackknifeAzimuths = 8;
constexpr int kJackknifeSectors = 2 * kJackknifeAzimuths;
constexpr int kJackknifeMinSectors = 4;  // fewer non-empty sectors: no jackknife

int sector_of(const glm::dvec3& v) {
  double az = std::atan2(v.x, v.y);
  if (az < 0) az += 2 * M_PI;
  const int a =
      std::min(static_cast<int>(az / (2 * M_PI) * kJackknifeAzimuths), kJackknifeAzimuths - 1);
  return a + (v.z < std::cos(M_PI / 4) ? kJackknifeAzimuths : 0);
}

// Delete-one-sector jackknife of T over the inliers of s (sun held at the fit's, LM from the fit's
// T): σ² = (G − 1)/G·Σ_g (T_(g) − T̄)², G the non-empty sectors. +inf when a refit fails; NaN when
// fewer than kJackknifeMinSectors sectors hold samples (no estimate).
double sector_jackknife_sigma(const LuminanceSamples& s, const std::vector<int>& inliers,
                              const TurbidityFit& fit, TurbidityFitOptions fo) {
  std::array<std::vector<int>, kJackknifeSectors> rest;
  std::array<int, kJackknifeSectors> count{};
  for (int i : inliers) ++count[sector_of(s.view[i])];
  int groups = 0;
  for (int c : count) groups += c > 0;
  if (groups < kJackknifeMinSectors) return std::numeric_limits<double>::quiet_NaN();
  fo.refine_sun = false;
  fo.start_turbidity = std::clamp(fit.turbidity, fo.turbidity_min, fo.turbidity_max);
  std::vector<double> t;
  for (int g = 0; g < kJackknifeSectors; ++g) {
    if (count[g] == 0) continue;
    std::vector<int> keep;
    keep.reserve(inliers.size());
    for (int i : inliers)
      if (sector_of(s.view[i]) != g) keep.push_back(i);
    const TurbidityFit f = fit_turbidity(s, keep, fit.sun, fo);
    if (f.termination == FitTermination::Failure) return std::numeric_limits<double>::infinity();
    t.push_back(f.turbidity);
  }
  const double mean = std::accumulate(t.begin(), t.end(), 0.0) / static_cast<double>(t.size());
  double ss = 0;
  for (double v : t) ss += (v - mean) * (v - mean);
  const double G = static_cast<double>(t.size());
  return std::sqrt((G - 1) / G * ss);
}

// The whole-sky check of the sun: the lowest mean squared log residual (weighted as in the fit)
// over suns at least poor_fit_sun_moved_rad from the fitted one — a kSunCheckStepRad grid of
// zenith rings with azimuth steps of about the same arc, each scanned over kSunCheckScanPoints
// uniform turbidities with the linear unknowns eliminated, the best kSunCheckRefits of them fitted
// in full — over the fit's own. At most kSunCheckSamples inliers (evenly spaced) take part. 1 when
// no far sun does better.
constexpr double kSunCheckStepRad = 15.0 * kDegree;
constexpr int kSunCheckScanPoints = 24;  // uniform in T: ΔT ≈ 1 over Preetham's domain
constexpr int kSunCheckSamples = 64;
constexpr int kSunCheckRefits = 3;
double far_sun_cost_ratio(const LuminanceSamples& s, const std::vector<int>& inliers,
                          const std::vector<double>& r, const Direction& sun,
                          TurbidityFitOptions fo, const TurbidityEstimateOptions& o) {
  const int n = static_cast<int>(inliers.size());
  if (n < 10) return 1.0;
  std::vector<int> pick;
  const int m = std::min(n, kSunCheckSamples);
  for (int k = 0; k < m; ++k) pick.push_back(inliers[static_cast<long long>(k) * n / m]);
  const LuminanceSamples in = subset_samples(s, pick);
  double sw = 0, own = 0;
  for (int k = 0; k < m; ++k) {
    const double w = in.w.empty() ? 1.0 : in.w[k], ri = r[pick[k]];
    sw += w * w, own += w * w * ri * ri;
  }
  own /= sw;
  if (!(own > 0) || !std::isfinite(own)) return 1.0;
  fo.refine_sun = false;
  std::vector<std::pair<double, Direction>> far;
  for (double zenith = 0.5 * kSunCheckStepRad; zenith < M_PI / 2; zenith += kSunCheckStepRad) {
    const int steps =
        std::max(1, static_cast<int>(std::ceil(2 * M_PI * std::sin(zenith) / kSunCheckStepRad)));
    for (int j = 0; j < steps; ++j) {
      const Direction d{zenith, 2 * M_PI * j / steps};
      if (angle_between(d, sun) < o.poor_fit_sun_moved_rad) continue;
      far.push_back({scan_mean_cost(in, d, fo, o.circumsolar_rad, kSunCheckScanPoints, false), d});
    }
  }
  // The best few far suns of the coarse scan get a full fit (scan and LM in T), whose weighted mean
  // squared residual is compared with the fit's own.
  const int keep = std::min<int>(kSunCheckRefits, static_cast<int>(far.size()));
  std::partial_sort(far.begin(), far.begin() + keep, far.end(),
                    [](const auto& a, const auto& b) { return a.first < b.first; });
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> rf;
  for (int k = 0; k < keep; ++k) {
    const TurbidityFit f = fit_turbidity(in, {}, far[k].second, fo);
    if (f.termination == FitTermination::Failure) continue;
    log_residuals(in, f, fo, &rf);
    double c = 0;
    for (int i = 0; i < m; ++i) {
      const double w = in.w.empty() ? 1.0 : in.w[i];
      c += w * w * rf[i] * rf[i];
    }
    best = std::min(best, c / sw);
  }
  return std::min(1.0, best / own);
}

}  // namespace

double effective_turbidity_min(const TurbidityEstimateOptions& o) {
  return o.turbidity_min == 0 ? sky_model_turbidity_min(o.sky_model) : o.turbidity_min;
}
double effective_turbidity_max(const TurbidityEstimateOptions& o) {
  return o.turbidity_max == 0 ? sky_model_turbidity_max(o.sky_model) : o.turbidity_max;
}

void validate_estimate_options(const TurbidityEstimateOptions& o) {
  check_sky_model(o.sky_model, "sky_model");
  check_ground_albedo(o.ground_albedo, "ground_albedo");
  if (o.robust_mode != RobustMode::Auto && o.robust_mode != RobustMode::Off &&
      o.robust_mode != RobustMode::Ransac)
    fail(ErrorKind::InvalidArgument, "robust_mode = ", static_cast<int>(o.robust_mode),
         ": expected 0 (auto), 1 (off) or 2 (ransac)");
  if (o.ransac_iterations < 1 || o.ransac_iterations > 100000)
    fail(ErrorKind::InvalidArgument, "ransac_iterations = ", o.ransac_iterations,
         ": must be in [1, 100000]");
  require_positive(o.ransac_threshold, "ransac_threshold");
  require_range(o.sun_search_rad, 0.0, M_PI, "sun_search_rad");
  require_range(o.circumsolar_rad, 0.0, M_PI / 4, "circumsolar_rad");
  require_positive(o.poor_fit_residual_rms, "poor_fit_residual_rms");
  require_range(o.poor_fit_inlier_fraction, 0.0, 1.0, "poor_fit_inlier_fraction");
  require_positive(o.poor_fit_sun_moved_rad, "poor_fit_sun_moved_rad");
  if (o.response_mode != ResponseMode::Auto && o.response_mode != ResponseMode::Held &&
      o.response_mode != ResponseMode::FitExponent)
    fail(ErrorKind::InvalidArgument, "response_mode = ", static_cast<int>(o.response_mode),
         ": expected 0 (auto), 1 (held) or 2 (fit exponent)");
  require_range(o.response_exponent, TurbidityFitOptions{}.response_exponent_min,
                TurbidityFitOptions{}.response_exponent_max, "response_exponent");
  require_finite(o.turbidity_min, "turbidity_min");
  require_finite(o.turbidity_max, "turbidity_max");
  const double lo = effective_turbidity_min(o), hi = effective_turbidity_max(o);
  const double dlo = sky_model_turbidity_min(o.sky_model),
               dhi = sky_model_turbidity_max(o.sky_model);
  if (lo < dlo || hi > dhi || !(lo < hi))
    fail(ErrorKind::OutOfDomain, "turbidity bounds [", lo, ", ", hi, "]: must satisfy ", dlo,
         " <= turbidity_min < turbidity_max <= ", dhi, " (the ", sky_model_name(o.sky_model),
         " model's domain; 0 selects the model's bound)");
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
  const int n_all = static_cast<int>(views.size());
  if (n_all < kMinSamples)
    fail(ErrorKind::NoData, "samples = ", n_all, ": at least ", kMinSamples,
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
      fail(ErrorKind::NoData, "samples: ", n_all, " samples but only ", distinct,
           " distinct sky directions; at least ", kMinSamples, " are needed");
  }

  TurbidityFitOptions fo;
  fo.sky_model = o.sky_model;
  fo.ground_albedo = o.ground_albedo;
  fo.turbidity_min = effective_turbidity_min(o);
  fo.turbidity_max = effective_turbidity_max(o);
  // The scan's step: ≈ 0.75 in T over Preetham's domain (32 points over [1.7, 25]), 0.6 over
  // Hosek–Wilkie's [1, 10] (16 points; its tables are 1 apart and linear between them).
  fo.scan_points = o.sky_model == SkyModel::HosekWilkie ? 16 : 32;
  fo.refine_sun = o.refine_sun && n_all >= 5;
  fo.refine_sun_zenith = o.refine_sun_zenith;
  fo.fit_response_exponent = o.response_mode == ResponseMode::FitExponent;
  fo.response_exponent = o.response_exponent;

  // Step 1: sun search. Steps 2–4 from that sun; with sun refinement they are redone once from the
  // refined sun when it moves the circumsolar cap onto other samples, so that the samples left
  // out are those around the sun the fit found.
  const LuminanceSamples all = make_luminance_samples(views, luminance, luminance_sigma);
  const Direction sun0 = fo.refine_sun && o.sun_search_rad > 0 ? search_sun(all, sun, fo, o) : sun;
  // Step 2's decision: circumsolar samples are left out when the sky shows model error beyond its
  // noise (σ_model of a clean fit of every sample above the median σ_log; always when the noise is
  // unknown, as for explicit samples). On a sky the model describes to within its noise they are
  // the most informative samples and stay (Table 1: σ_T 3 % lower at T = 7 with them).
  bool exclude = o.circumsolar_rad > 0;
  TurbidityFit probe_fit;
  if (exclude && !all.sigma_log.empty()) {
    TurbidityFitOptions probe = fo;
    probe.refine_sun = false;
    probe_fit = fit_turbidity(all, {}, sun0, probe);
    if (probe_fit.termination != FitTermination::Failure) {
      std::vector<double> r;
      log_residuals(all, probe_fit, probe, &r);
      exclude = model_sigma(all, r, {}) > median_noise(all);
    }
  }
  // Without exclusion and sun refinement the probe is step 3's clean fit: not done twice.
  const bool reuse = !exclude && !fo.refine_sun && probe_fit.termination != FitTermination::Failure;
  Pass pass = robust_fit(all, sun0, fo, o, exclude, reuse ? &probe_fit : nullptr);
  if (fo.refine_sun && pass.fit.termination != FitTermination::Failure) {
    Pass again = robust_fit(all, pass.fit.sun, fo, o, exclude);
    if (again.keep != pass.keep && again.fit.termination != FitTermination::Failure)
      pass = std::move(again);
  }
  const TurbidityFit& fit = pass.fit;
  const std::vector<double>& r = pass.r;
  const std::vector<int>& inliers = pass.inliers;
  const int n = static_cast<int>(pass.keep.size());
  TurbidityEstimate out;
  out.sky_model = o.sky_model;
  out.ground_albedo = o.ground_albedo;
  out.samples_used = n_all;
  out.circumsolar_excluded = pass.circumsolar_excluded;
  out.inliers = static_cast<int>(inliers.size());
  out.robust_used = pass.robust_used;
  out.flags = pass.flags;
  const double sigma_m = pass.sigma_m;
  out.turbidity = fit.turbidity;
  out.turbidity_sigma = fit.turbidity_sigma;
  out.termination = fit.termination;
  out.iterations = fit.iterations;
  out.initial_cost = fit.initial_cost;
  out.final_cost = fit.final_cost;
  out.sun = fit.sun;
  out.model_sigma = sigma_m;
  out.response_exponent = fit.response_exponent;
  out.response_exponent_sigma = fit.response_exponent_sigma;
  out.turbidity_response_correlation = fit.turbidity_response_correlation;
  if (fo.fit_response_exponent) out.flags |= kEstimateResponseFitted;
  if (fo.refine_sun && fit.termination != FitTermination::Failure) out.flags |= kEstimateSunRefined;
  if (fit.at_bound) out.flags |= kEstimateAtBound;
  if (fit.termination == FitTermination::Failure) return out;

  // Step 5: report.
  {
    double sum = 0;
    for (int i : inliers) sum += r[i] * r[i];
    out.residual_rms = inliers.empty() ? std::numeric_limits<double>::infinity()
                                       : std::sqrt(sum / static_cast<double>(inliers.size()));
    if (!(out.residual_rms <= o.poor_fit_residual_rms)) out.flags |= kEstimateHighResidual;
    if (out.inliers < o.poor_fit_inlier_fraction * n) out.flags |= kEstimateFewInliers;
    if (fo.refine_sun && angle_between(out.sun, sun) > o.poor_fit_sun_moved_rad)
      out.flags |= kEstimateSunMoved;

    // A sky the model fits to within its noise (σ_model at most the median σ_log), or to within
    // kNegligibleModelSigma, leaves residuals that move T by nothing that matters: the curvature
    // σ holds, and no far sun can halve a residual that is the noise itself. Only a sky with
    // model error gets the jackknife and the whole-sky check.
    const bool model_error = !(sigma_m <= std::max(median_noise(pass.s), kNegligibleModelSigma));
    out.turbidity_sigma_fit = fit.turbidity_sigma;
    out.turbidity_sigma_sky = model_error ? sector_jackknife_sigma(pass.s, inliers, fit, fo)
                                          : std::numeric_limits<double>::quiet_NaN();
    if (std::isfinite(out.turbidity_sigma_sky))
      out.turbidity_sigma = std::max(out.turbidity_sigma, out.turbidity_sigma_sky);
    if (fo.fit_response_exponent &&
        (fit.response_at_bound ||
         !(std::fabs(fit.turbidity_response_correlation) <= kResponseSeparableCorrelation)))
      out.flags |= kEstimateNotSeparable;
    if (!fit.at_bound && std::isfinite(out.turbidity_sigma) &&
        (out.turbidity - out.turbidity_sigma <= fo.turbidity_min ||
         out.turbidity + out.turbidity_sigma >= fo.turbidity_max))
      out.flags |= kEstimateNearBound;
    if (model_error)
      out.sun_mismatch_cost_ratio = far_sun_cost_ratio(pass.s, inliers, r, fit.sun, fo, o);
    if (out.sun_mismatch_cost_ratio < kSunMismatchCostRatio) out.flags |= kEstimateSunMismatch;
    if (out.flags &
        (kEstimateHighResidual | kEstimateFewInliers | kEstimateSunMoved | kEstimateAtBound |
         kEstimateNotSeparable | kEstimateNearBound | kEstimateSunMismatch))
      out.flags |= kEstimatePoorFit;
  }

  // Step 6: the T that drives Γ.
  const AttenuationTurbidity at = attenuation_turbidity(
      o.sky_model, out.turbidity, out.turbidity_sigma, o.ground_albedo, out.sun);
  out.attenuation_turbidity = at.turbidity;
  out.attenuation_turbidity_sigma = at.sigma;
  return out;
}

}  // namespace aerial
