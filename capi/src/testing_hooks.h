/* Test seam (not installed, not in aerial.h): counts of the work libaerial has done in this
 * process (core/common/work_counters.hpp), so that tests bound work by counting it. Exported as
 * aerial_testing_* (the version script lets aerial_* out); applications have no declaration. */
#ifndef AERIAL_TESTING_HOOKS_H
#define AERIAL_TESTING_HOOKS_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct aerial_testing_work_counts {
  int64_t sky_draws;     /* pixels the sky sampler drew (aerial_turbidity_estimate, trackers) */
  int64_t image_decodes; /* PNG/JPEG/EXR decodes started (files past the pixel-limit check) */
  int64_t image_bytes;   /* bytes of decoded-image buffers allocated */
} aerial_testing_work_counts;

/* Fills *out with the totals since the library was loaded. */
__attribute__((visibility("default"))) void aerial_testing_work_counts_get(
    aerial_testing_work_counts* out);

#ifdef __cplusplus
}
#endif

#endif
