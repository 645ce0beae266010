// Translation of the estimation structs between the C ABI and core, shared by the estimate and
// tracker shims.
#pragma once

#include <array>

#include "aerial/aerial.h"
#include "capi/src/firewall.hpp"
#include "core/estimate/sky_sampler.hpp"
#include "core/estimate/turbidity_estimator.hpp"

namespace aerial::capi {

aerial_estimate_options estimate_options_defaults();
aerial_estimate_result estimate_result_defaults();

// NULL → defaults; else struct_size checked and an older (smaller) struct completed by defaults.
aerial_estimate_options read_estimate_options(const aerial_estimate_options* options);
TurbidityEstimateOptions to_core_estimate_options(const aerial_estimate_options& o);

// Sampler options; the mask (if any) is translated into *mask_storage, which must outlive use.
SkySamplerOptions to_core_sampler_options(const aerial_estimate_options& o,
                                          ImageView* mask_storage);

// Finite, above the horizon (OutOfDomain naming "sun" otherwise).
Direction to_core_sun(aerial_direction sun);

// The public result of a core estimate (airlight when given).
aerial_estimate_result to_public_result(const TurbidityEstimate& e,
                                        const std::array<double, 3>* airlight);

}  // namespace aerial::capi
