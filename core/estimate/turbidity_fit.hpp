// Least-squares fit of turbidity to relative sky luminances (paper Sect. 3, Eq. 9).
//
// Eq. 9 compares luminance ratios Y_i/Y_ref of the image with F(θ_i,γ_i)/F(θ_ref,γ_ref) of the
// Perez/Preetham model (Eq. 6; Y_z cancels). With a single reference pixel its noise enters every
// term of the sum. Here the reference is replaced by a fitted scale k:
//     r_i(T, k) = k·F(θ_i, γ_i; T) − y_i,   y_i = Y_i / median(Y),
// i.e. Eq. 9 with 1/F_ref(T) and 1/Y_ref merged into the one unknown k that makes Err smallest. k
// is linear, so for a fixed T it has the closed form k* = Σ F_i y_i / Σ F_i², and the coarse scan
// of Err(T) = Σ y_i² − (Σ F_i y_i)² / Σ F_i² over the domain costs no solve. With per-sample noise
// σ_i (8-bit quantisation, known from the pixel codes) each residual is weighted by 1/σ_i (w_i² in
// the sums above): sRGB codes are coarser in linear light for bright pixels, so they count less.
// Err(T) is not convex (SPEC §3): the scan picks the basin, Levenberg–Marquardt (ceres::TinySolver,
// analytic Jacobian) polishes it. T is bounded to [turbidity_min, turbidity_max] by evaluating the
// model at the clamped T (zero slope beyond the bound, so LM stops there and the bound flag is
// set).
//
// With sun refinement the sun's zenith and azimuth are two more LM parameters (automatic
// differentiation), started from the given sun and the T-only fit.
#pragma once

#include <cstdint>
#include <vector>

#include "core/common/direction.hpp"

namespace aerial {

enum class FitTermination { Converged = 0, NoConvergence = 1, Failure = 2 };

struct TurbidityFitOptions {
  double turbidity_min = 1.7;
  double turbidity_max = 25.0;
  int scan_points = 32;     // coarse grid over [min, max]; ΔT ≈ 0.75 over the default domain
  int max_iterations = 50;  // LM
  bool refine_sun = false;
};

struct TurbidityFit {
  double turbidity = 0;
  double scale = 0;            // k
  double turbidity_sigma = 0;  // √(s²·(JᵀJ)⁻¹_TT), s² = Σr² / (n − parameters)
  FitTermination termination = FitTermination::Failure;
  int iterations = 0;
  double initial_cost = 0;  // ½Σr² at the LM start (after the scan)
  double final_cost = 0;
  bool at_bound = false;
  Direction sun;  // the sun of the final fit (refined or as given)
};

// Samples prepared once for many fits (unit view vectors and y_i normalised by their median).
struct LuminanceSamples {
  std::vector<double> cos_theta;  // cos of the view zenith angle
  std::vector<glm::dvec3> view;   // unit vectors
  std::vector<double> y;          // relative luminance, median 1
  std::vector<double> w;          // residual weights 1/σ_i (mean 1), empty = all 1
  int size() const { return static_cast<int>(y.size()); }
};

// Builds LuminanceSamples from views and positive luminances (any scale), with optional per-sample
// noise σ_i (same units as luminance, > 0): residuals are then weighted by 1/σ_i, the maximum-
// likelihood fit for independent Gaussian noise. No checks: the caller validated (directions above
// the horizon, luminance finite and > 0, σ finite and > 0).
LuminanceSamples make_luminance_samples(const std::vector<glm::dvec3>& view,
                                        const std::vector<double>& luminance,
                                        const std::vector<double>* sigma = nullptr);

// Fit on the subset `index` of s (all samples if index is empty). Needs ≥ 3 samples (5 with sun
// refinement); fewer gives termination Failure.
TurbidityFit fit_turbidity(const LuminanceSamples& s, const std::vector<int>& index,
                           const Direction& sun, const TurbidityFitOptions& options);

// Relative residuals |k·F_i(T) − y_i| / (k·F_i(T)) of every sample for a fitted model.
void relative_residuals(const LuminanceSamples& s, const TurbidityFit& fit,
                        std::vector<double>* out);

}  // namespace aerial
