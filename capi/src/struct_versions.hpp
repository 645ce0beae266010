// The versions of every struct with a struct_size (docs/conventions.md "struct_size"): where each
// version ends, oldest first, sizeof last. A version ends at the end of its last field (the offset
// plus size of the field before the header's "--- appended ... ---" comment), so that both the
// older struct's sizeof and the end of its last field are accepted. check_struct takes struct_size
// from the first entry up to sizeof; read_struct reads whole versions of an input (a size between
// two entries reads the older version, the rest as defaults); write_struct writes whole versions of
// an output. A struct that has never had a field appended has the one entry sizeof.
#pragma once

#include <cstddef>

#include "aerial/aerial.h"

namespace aerial::capi {

#define AERIAL_FIELD_END_OF(T, f) (offsetof(T, f) + sizeof(static_cast<T*>(nullptr)->f))

template <typename T>
struct StructVersions {
  static constexpr std::size_t ends[] = {sizeof(T)};
};

#define AERIAL_STRUCT_VERSIONS(T, ...)                              \
  template <>                                                       \
  struct StructVersions<T> {                                        \
    static constexpr std::size_t ends[] = {__VA_ARGS__, sizeof(T)}; \
  };

AERIAL_STRUCT_VERSIONS(aerial_context_options,
                       AERIAL_FIELD_END_OF(aerial_context_options, thread_count))
AERIAL_STRUCT_VERSIONS(aerial_lut_desc, AERIAL_FIELD_END_OF(aerial_lut_desc, elevation_max_rad))
AERIAL_STRUCT_VERSIONS(aerial_estimate_options,
                       AERIAL_FIELD_END_OF(aerial_estimate_options, sky_mask),
                       AERIAL_FIELD_END_OF(aerial_estimate_options, response_exponent))
AERIAL_STRUCT_VERSIONS(aerial_tracker_options,
                       AERIAL_FIELD_END_OF(aerial_tracker_options, reset_sigma),
                       AERIAL_FIELD_END_OF(aerial_tracker_options, airlight_time_constant_s),
                       AERIAL_FIELD_END_OF(aerial_tracker_options, airlight_outlier_ratio))
AERIAL_STRUCT_VERSIONS(aerial_tracker_result,
                       AERIAL_FIELD_END_OF(aerial_tracker_result, airlight_rgb))
AERIAL_STRUCT_VERSIONS(aerial_sky_render_desc,
                       AERIAL_FIELD_END_OF(aerial_sky_render_desc, projection))
AERIAL_STRUCT_VERSIONS(aerial_render_options,
                       AERIAL_FIELD_END_OF(aerial_render_options, target_airlight_rgb))
AERIAL_STRUCT_VERSIONS(aerial_render_report,
                       AERIAL_FIELD_END_OF(aerial_render_report, pixels_below_floor))
#undef AERIAL_STRUCT_VERSIONS

// The oldest accepted struct_size of T.
template <typename T>
constexpr std::size_t min_struct_size() {
  return StructVersions<T>::ends[0];
}

}  // namespace aerial::capi
