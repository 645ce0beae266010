// Translation of the estimation structs between the C ABI and core, shared by the estimate and
// tracker shims.
#pragma once

#include <array>
#include <cstddef>
#include <iterator>

#include "aerial/aerial.h"
#include "capi/src/firewall.hpp"
#include "capi/src/projection_convert.hpp"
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

// The projection of a frame: *projection, or (projection NULL) the profile's geometry; NULL
// without a profile geometry is InvalidArgument naming `name`.
Projection frame_projection(const aerial_projection* projection, const CameraProfile* profile,
                            const char* name);

// Finite, above the horizon (OutOfDomain naming "sun" otherwise).
Direction to_core_sun(aerial_direction sun);

// Where each field of aerial_estimate_result ends, in order: a caller's struct_size is honoured
// down to the last whole field inside it, so an odd size never receives half a double (the
// estimate entry points and aerial_tracker_update's estimate).
#define AERIAL_FIELD_END(f) \
  (offsetof(aerial_estimate_result, f) + sizeof(aerial_estimate_result::f))
inline constexpr std::size_t kEstimateResultFieldEnds[] = {
    AERIAL_FIELD_END(struct_size),
    AERIAL_FIELD_END(turbidity),
    AERIAL_FIELD_END(turbidity_sigma),
    AERIAL_FIELD_END(termination),
    AERIAL_FIELD_END(iterations),
    AERIAL_FIELD_END(initial_cost),
    AERIAL_FIELD_END(final_cost),
    AERIAL_FIELD_END(samples_used),
    AERIAL_FIELD_END(inliers),
    AERIAL_FIELD_END(robust_used),
    AERIAL_FIELD_END(flags),
    AERIAL_FIELD_END(sun),
    AERIAL_FIELD_END(airlight_rgb),
    AERIAL_FIELD_END(sky_model),
    AERIAL_FIELD_END(circumsolar_excluded),
    AERIAL_FIELD_END(ground_albedo),
    AERIAL_FIELD_END(attenuation_turbidity),
    AERIAL_FIELD_END(attenuation_turbidity_sigma),
    AERIAL_FIELD_END(residual_rms),
    AERIAL_FIELD_END(model_sigma),
    AERIAL_FIELD_END(response_exponent),
    AERIAL_FIELD_END(response_exponent_sigma),
    AERIAL_FIELD_END(turbidity_response_correlation),
    AERIAL_FIELD_END(turbidity_sigma_fit),
    AERIAL_FIELD_END(turbidity_sigma_sky),
    AERIAL_FIELD_END(sun_mismatch_cost_ratio)};
#undef AERIAL_FIELD_END
static_assert(std::end(kEstimateResultFieldEnds)[-1] == sizeof(aerial_estimate_result),
              "kEstimateResultFieldEnds must end with aerial_estimate_result's last field");

// r into the caller's result: the whole fields inside its struct_size (checked by the caller),
// nothing past them; struct_size kept.
void write_estimate_result(const aerial_estimate_result& r, aerial_estimate_result* out);

// The public result of a core estimate (airlight when given).
aerial_estimate_result to_public_result(const TurbidityEstimate& e,
                                        const std::array<double, 3>* airlight);

}  // namespace aerial::capi
