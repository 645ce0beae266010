// Least-squares fit of turbidity to relative sky luminances (paper Sect. 3, Eq. 9), for either sky
// model (core/estimate/sky_shape.hpp).
//
// Residuals are relative, on log luminance:
//     r_i(T, a) = w_i·(log F(θ_i, γ_i; T) + a − log y_i),   y_i = Y_i / median(Y),
// i.e. Eq. 9's ratios with the reference replaced by a fitted scale k = e^a (Y_z, or Hosek–Wilkie's
// L_M, and 1/Y_ref merged into one unknown). Why log: real skies miss either model by 10–20 % in
// shape (docs/sky_models.md); a misfit of that size is a multiplicative error, so on a linear scale
// the bright circumsolar and horizon samples dominate Err and drag T between basins, while on log
// luminance every direction counts by its relative error. For small noise the two are the same
// estimator (log(kF) − log y ≈ (kF − y)/y) once w_i = y_i/σ_i, so model skies are fitted as well as
// before. w_i is 1/σ_log,i with σ_log,i² = (σ_i/Y_i)² + σ_model² (the estimator sets w; see
// turbidity_estimator.hpp for σ_model).
//
// a is linear: for a fixed T, a* = Σw²(log y − log F)/Σw² and Err(T) = Σw²(d − a*)², d = log y −
// log F, so the coarse scan of Err over the domain costs no solve. Err(T) is not convex
// (docs/equations.md §3): the scan picks up to three basins, Levenberg–Marquardt
// (ceres::TinySolver, automatic differentiation) polishes each and the lowest cost wins. T is
// bounded to [turbidity_min, turbidity_max] by evaluating the model at the clamped T (zero slope
// beyond the bound, so LM stops there and the bound flag is set).
//
// With sun refinement the sun's zenith and azimuth are two more LM parameters, started from the
// given sun (or the coarse azimuth search of search_sun_azimuth) and the T-only fit.
//
// Camera response. A display-referred frame (8-bit JPEG/PNG from a camera with an unknown tone
// curve) decoded as sRGB gives values y ≈ c·Y^p, p the response exponent (1 for a linear camera;
// sky cameras' tone curves give p ≈ 0.4–0.7). Then log y = p·log F(T) + a: the residual becomes
//     r_i(T, a, p) = w_i·(p·log F(θ_i, γ_i; T) + a − log y_i).
// p scales every log contrast of the sky alike, while T changes the shape (the circumsolar peak
// against the horizon brightening against the zenith), so on a frame with enough of the sky the
// two are told apart: p is fitted with T (fit_response_exponent), a third LM parameter that is
// linear like a, so the coarse scan still eliminates it in closed form. Where they cannot be told
// apart (a narrow slice of sky), the correlation of T and p in the fit's covariance says so.
#pragma once

#include <cstdint>
#include <vector>

#include "core/common/direction.hpp"
#include "core/sky/perez.hpp"
#include "core/sky/sky_model.hpp"

namespace aerial {

// The response exponent of a linear frame (float HDR, explicit samples): values ∝ luminance.
constexpr double kLinearResponseExponent = 1.0;

enum class FitTermination { Converged = 0, NoConvergence = 1, Failure = 2 };

struct TurbidityFitOptions {
  SkyModel sky_model = SkyModel::Preetham;
  double ground_albedo = kDefaultGroundAlbedo;  // Hosek–Wilkie only
  double turbidity_min = kSkyTurbidityMin;
  double turbidity_max = kSkyTurbidityMax;
  int scan_points = 32;        // coarse grid over [min, max]; ΔT ≈ 0.75 over Preetham's domain
  int max_iterations = 50;     // LM
  int max_starts = 3;          // LM runs from up to this many of the scan's local minima
  double start_turbidity = 0;  // > 0: no scan, LM starts here (a refit of the same basin)
  bool refine_sun = false;
  bool refine_sun_zenith = true;  // false: only the sun's azimuth is refined (zenith as given)
  // The response exponent p: fitted within [response_exponent_min, response_exponent_max] when
  // fit_response_exponent, else held at response_exponent (1: a linear frame). Bounds: no camera
  // response compresses log contrast below a fifth or expands it threefold; beyond them the
  // exponent only trades against T.
  bool fit_response_exponent = false;
  double response_exponent = kLinearResponseExponent;
  double response_exponent_min = 0.2;
  double response_exponent_max = 3.0;
};

struct TurbidityFit {
  double turbidity = 0;
  double log_scale = 0;        // a = log k
  double turbidity_sigma = 0;  // √(s²·(JᵀJ)⁻¹_TT), s² = Σr² / (n − parameters)
  double response_exponent = kLinearResponseExponent;  // p (fitted, or as given)
  double response_exponent_sigma = 0;                  // its 1σ (0 when held)
  double turbidity_response_correlation = 0;  // corr(T, p) of the covariance (0 when p is held)
  bool response_at_bound = false;             // p ended on a bound of its range
  FitTermination termination = FitTermination::Failure;
  int iterations = 0;
  double initial_cost = 0;  // ½Σr² at the LM start (after the scan)
  double final_cost = 0;
  bool at_bound = false;
  Direction sun;  // the sun of the final fit (refined or as given)
};

// Samples prepared once for many fits.
struct LuminanceSamples {
  std::vector<double> cos_theta;  // cos of the view zenith angle
  std::vector<glm::dvec3> view;   // unit vectors
  std::vector<double> log_y;      // log of luminance / median
  std::vector<double> sigma_log;  // σ of log y from the input's noise (σ_i / Y_i); empty = unknown
  std::vector<double> w;          // residual weights (mean 1) the fit uses; empty = all 1
  int size() const { return static_cast<int>(log_y.size()); }
};

// Builds LuminanceSamples from views and positive luminances (any scale), with optional per-sample
// noise σ_i (same units as luminance, > 0). Weights start as 1/σ_log,i (normalised to a mean of 1)
// when σ is given. No checks: the caller validated (directions above the horizon, luminance finite
// and > 0, σ finite and > 0).
LuminanceSamples make_luminance_samples(const std::vector<glm::dvec3>& view,
                                        const std::vector<double>& luminance,
                                        const std::vector<double>* sigma = nullptr);

// The subset `keep` of s (indices into s), in order.
LuminanceSamples subset_samples(const LuminanceSamples& s, const std::vector<int>& keep);

// Fit on the subset `index` of s (all samples if index is empty). Needs ≥ 3 samples (5 with sun
// refinement); fewer gives termination Failure.
TurbidityFit fit_turbidity(const LuminanceSamples& s, const std::vector<int>& index,
                           const Direction& sun, const TurbidityFitOptions& options);

// Lowest mean squared log residual (scale eliminated) over a coarse geometric T grid of `points`
// turbidities for one sun, over the
// samples farther than exclusion_rad from that sun (∞ when fewer than 3 remain). The cheap
// objective of the coarse sun search.
// geometric: the grid is geometric (finer at low T, for the sun search); else uniform, which for
// Preetham costs two exponentials per sample instead of two per sample and grid point.
double scan_mean_cost(const LuminanceSamples& s, const Direction& sun,
                      const TurbidityFitOptions& options, double exclusion_rad, int points,
                      bool geometric = true);

// Signed log residuals log(k·F_i(T)) − log y_i of every sample for a fitted model (unweighted).
void log_residuals(const LuminanceSamples& s, const TurbidityFit& fit,
                   const TurbidityFitOptions& options, std::vector<double>* out);

}  // namespace aerial
