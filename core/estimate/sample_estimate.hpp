// Turbidity from samples the caller measured (directions and luminances, no frame): the fit of
// paper Eq. 9 (turbidity_estimator) and the sky-structure assessment (estimate_quality) on them.
#pragma once

#include <cstdint>
#include <string>

#include "core/common/direction.hpp"
#include "core/estimate/turbidity_estimator.hpp"

namespace aerial {

// Largest sample count of one estimate_turbidity_samples call.
constexpr std::int64_t kMaxExplicitSamples = 10000000;

struct SampleEstimate {
  TurbidityEstimate estimate;
  std::string structure_note;  // why the sky has no usable structure (estimate_quality.hpp), or ""
};

// Validates before fitting (naming the argument): count in [0, kMaxExplicitSamples]
// (InvalidArgument), at least 3 (NoData), the arrays not NULL, each direction finite
// (InvalidArgument) and above the horizon, zenith in [0, π/2) (OutOfDomain).
SampleEstimate estimate_turbidity_samples(const Direction* directions, const double* luminance,
                                          std::int64_t count, const Direction& sun,
                                          const TurbidityEstimateOptions& options);

}  // namespace aerial
