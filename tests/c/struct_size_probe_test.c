/* Struct-size probe of the estimate result (issue 9): for every struct_size from 0 to sizeof + 8 the
 * call either returns a status, or writes only whole fields that lie inside the given size and
 * nothing beyond it. A field table from offsetof says where each field ends; the buffer is
 * pre-filled with a pattern, and every byte of a field that does not fit, and every byte past the
 * size, must still hold the pattern afterwards. (Before the fix struct_size 12 was accepted and
 * bytes 8–11 of the turbidity double were written.) */
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "aerial/aerial.h"

#define FIELD(f) {offsetof(aerial_estimate_result, f), sizeof(((aerial_estimate_result*)0)->f), #f}
static const struct {
  size_t offset, size;
  const char* name;
} kFields[] = {FIELD(struct_size),   FIELD(turbidity),     FIELD(turbidity_sigma),
               FIELD(termination),   FIELD(iterations),    FIELD(initial_cost),
               FIELD(final_cost),    FIELD(samples_used),  FIELD(inliers),
               FIELD(robust_used),   FIELD(flags),         FIELD(sun),
               FIELD(airlight_rgb),  FIELD(sky_model),     FIELD(circumsolar_excluded),
               FIELD(ground_albedo), FIELD(attenuation_turbidity),
               FIELD(attenuation_turbidity_sigma), FIELD(residual_rms), FIELD(model_sigma)};
#define PATTERN 0xA5

int main(void) {
  const double deg = 3.14159265358979323846 / 180.0;
  aerial_direction dirs[40], sun;
  double lum[40];
  int i, accepted = 0;
  size_t size, f, b;
  sun.zenith_rad = 40 * deg;
  sun.azimuth_rad = 135 * deg;
  for (i = 0; i < 40; ++i) {
    aerial_direction ref = {0, 0};
    dirs[i].zenith_rad = (10 + 2 * i) * deg;
    dirs[i].azimuth_rad = (37 * i % 360) * deg;
    if (aerial_sky_luminance_ratio(3.0, sun, dirs[i], ref, &lum[i]) != AERIAL_OK) {
      fprintf(stderr, "luminance ratio failed: %s\n", aerial_last_error());
      return 1;
    }
  }
  for (size = 0; size <= sizeof(aerial_estimate_result) + 8; ++size) {
    unsigned char buf[sizeof(aerial_estimate_result) + 16];
    aerial_status s;
    uint32_t size32 = (uint32_t)size;
    memset(buf, PATTERN, sizeof buf);
    if (size >= sizeof(uint32_t)) memcpy(buf, &size32, sizeof size32);
    s = aerial_estimate_turbidity_samples(dirs, lum, 40, sun, NULL, (aerial_estimate_result*)buf);
    if (size < sizeof(uint32_t)) continue; /* struct_size itself does not fit: nothing to check */
    if (s != AERIAL_OK) continue;          /* a status: allowed */
    ++accepted;
    for (b = size; b < sizeof buf; ++b)
      if (buf[b] != PATTERN) {
        fprintf(stderr, "struct_size %zu: byte %zu past the size was written\n", size, b);
        return 1;
      }
    for (f = 0; f < sizeof kFields / sizeof kFields[0]; ++f) {
      if (kFields[f].offset + kFields[f].size <= size) continue; /* fits: may be written */
      for (b = kFields[f].offset; b < kFields[f].offset + kFields[f].size && b < size; ++b)
        if (buf[b] != PATTERN) {
          fprintf(stderr, "struct_size %zu: part of field %s (bytes %zu-%zu) was written\n", size,
                  kFields[f].name, kFields[f].offset, kFields[f].offset + kFields[f].size);
          return 1;
        }
    }
  }
  if (accepted == 0) {
    fprintf(stderr, "no struct_size was accepted (not even sizeof)\n");
    return 1;
  }
  printf("struct_size probe: %d sizes accepted, every write whole fields inside the size\n",
         accepted);
  return 0;
}
