// The test seam of capi/src/testing_hooks.h: the core's work counters, read.
#include "capi/src/testing_hooks.h"

#include "core/common/work_counters.hpp"

extern "C" void aerial_testing_work_counts_get(aerial_testing_work_counts* out) {
  if (!out) return;
  const aerial::WorkCounters& c = aerial::work_counters();
  out->sky_draws = c.sky_draws.load(std::memory_order_relaxed);
  out->image_decodes = c.image_decodes.load(std::memory_order_relaxed);
  out->image_bytes = c.image_bytes.load(std::memory_order_relaxed);
}
