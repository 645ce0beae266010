/* Prints Γ computed through the C ABI, for the C# tests to compare against what they get
 * through P/Invoke (same library, same inputs: the values must agree to the last bit, so any
 * marshalling or struct-layout error shows). Columns:
 *   model,turbidity,height_m,elevation_rad,camera,distance_m,gamma_r,gamma_g,gamma_b
 * The struct layouts the C# layout test compares with (sizeof/offsetof of every field of every
 * header struct) come from tests/abi/header_model.py --layout-csv: clang's AST of aerial.h and a
 * probe generated from it, nothing listed by hand. */
#include <stdio.h>
#include <stdlib.h>

#include "aerial/aerial.h"

#define CHECK(call)                                                                        \
  do {                                                                                     \
    aerial_status s_ = (call);                                                             \
    if (s_ != AERIAL_OK) {                                                                 \
      fprintf(stderr, "%s: %s: %s\n", #call, aerial_status_name(s_), aerial_last_error()); \
      return 1;                                                                            \
    }                                                                                      \
  } while (0)

int main(void) {
  const char* cameras[] = {"srgb", "canon-eos-5d-mark-ii", "nikon-d5100"};
  const double turbidities[] = {1.0, 2.5, 7.0};
  const double heights[] = {0.0, 800.0};
  const double elevations[] = {0.0, 0.25};
  const double distances[] = {0.0, 10.0, 750.0, 5000.0, 23456.7, 100000.0};
  const int nd = (int)(sizeof distances / sizeof distances[0]);
  printf("model,turbidity,height_m,elevation_rad,camera,distance_m,gamma_r,gamma_g,gamma_b\n");
  aerial_context* ctx = NULL;
  CHECK(aerial_context_create(NULL, &ctx));
  for (int c = 0; c < 3; ++c) {
    CHECK(aerial_context_set_camera(ctx, cameras[c]));
    for (int model = 0; model < 3; ++model)
      for (int t = 0; t < 3; ++t)
        for (int h = 0; h < 2; ++h)
          for (int e = 0; e < 2; ++e) {
            aerial_atmosphere atm;
            CHECK(aerial_atmosphere_defaults(&atm));
            atm.turbidity = turbidities[t];
            atm.observer_height_m = heights[h];
            atm.scattering_model = model;
            double g[3 * 6];
            CHECK(aerial_attenuation_compute(ctx, &atm, elevations[e], distances, nd, g));
            for (int i = 0; i < nd; ++i)
              printf("%d,%.17g,%.17g,%.17g,%s,%.17g,%.17g,%.17g,%.17g\n", model, atm.turbidity,
                     atm.observer_height_m, elevations[e], cameras[c], distances[i], g[3 * i],
                     g[3 * i + 1], g[3 * i + 2]);
          }
  }
  aerial_context_destroy(ctx);
  return 0;
}
