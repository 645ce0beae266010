// Turbidity estimation (paper Sect. 3): sky samples → T, σ_T and a report, with RANSAC for clouds.
//
// Robust modes: Off fits all samples; Ransac always runs RANSAC; Auto fits all samples first and
// runs RANSAC only when that clean fit's residuals show outliers (more than max(2, N/50) samples
// whose relative residual exceeds ransac_threshold; 8-bit quantisation alone gives ≈ 0.5 %, far
// below the 5 % default). RANSAC (MSAC scoring): fit random 4-sample subsets (two unknowns T and k,
// two spare samples against degenerate fits), score every sample with min(ρ², threshold²), keep the
// best, then refit on its consensus set twice (inliers re-selected after the first refit).
#pragma once

#include <cstdint>
#include <vector>

#include "core/common/direction.hpp"
#include "core/estimate/turbidity_fit.hpp"

namespace aerial {

enum class RobustMode { Auto = 0, Off = 1, Ransac = 2 };

// Same bit values as the C ABI's AERIAL_ESTIMATE_* flags.
constexpr std::uint32_t kEstimateRansacSkipped = 0x1u;
constexpr std::uint32_t kEstimateRansacUsed = 0x2u;
constexpr std::uint32_t kEstimateSunRefined = 0x4u;
constexpr std::uint32_t kEstimateAtBound = 0x8u;
constexpr std::uint32_t kEstimateAirlightSet = 0x10u;

struct TurbidityEstimateOptions {
  RobustMode robust_mode = RobustMode::Auto;
  int ransac_iterations = 50;
  double ransac_threshold = 0.05;  // on the relative residual |k·F_i − y_i| / (k·F_i)
  bool refine_sun = false;
  double turbidity_min = 1.7;
  double turbidity_max = 25.0;
  std::uint64_t seed = 1;
};

struct TurbidityEstimate {
  double turbidity = 0;
  double turbidity_sigma = 0;
  FitTermination termination = FitTermination::Failure;
  int iterations = 0;
  double initial_cost = 0;
  double final_cost = 0;
  int samples_used = 0;
  int inliers = 0;
  bool robust_used = false;
  std::uint32_t flags = 0;
  Direction sun;
};

// Validates options (InvalidArgument/OutOfDomain naming the field) and the sun (OutOfDomain below
// the horizon). NoData when fewer than 3 samples. views: unit vectors above the horizon; luminance
// finite and > 0 (checked; InvalidArgument naming the index otherwise). luminance_sigma (optional,
// same length, finite and > 0) weights the residuals by 1/σ_i (the frame sampler's quantisation σ).
TurbidityEstimate estimate_turbidity(const std::vector<glm::dvec3>& views,
                                     const std::vector<double>& luminance, const Direction& sun,
                                     const TurbidityEstimateOptions& options,
                                     const std::vector<double>* luminance_sigma = nullptr);

void validate_estimate_options(const TurbidityEstimateOptions& options);

}  // namespace aerial
