/* texture: what an engine integration does with aerial, in plain C against aerial.h only.
 *   1. fill the default distance LUT for an atmosphere (the texture to upload),
 *   2. look Γ up the way a GPU bilinear sampler does, with the documented texel mapping
 *      (u = cbrt(s / s_max), half-texel offsets) re-implemented here as a shader would,
 *   3. compare with aerial_attenuation_compute at distances between texels, and apply Eq. 16 to a
 * pixel. Exit status 0 when every lookup is within 1/1024 of the exact Γ (the LUT's contract). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "aerial/aerial.h"

static double sample_linear(const float* texels, int width, double u_tex, int channel) {
  /* GL_LINEAR with clamp-to-edge on a width×1 RGBA texture */
  double x = u_tex * width - 0.5;
  int x0;
  double f;
  if (x < 0) x = 0;
  if (x > width - 1) x = width - 1;
  x0 = (int)x;
  if (x0 > width - 2) x0 = width - 2;
  f = x - x0;
  return texels[4 * x0 + channel] * (1 - f) + texels[4 * (x0 + 1) + channel] * f;
}

int main(void) {
  aerial_context* ctx = NULL;
  aerial_atmosphere atm;
  aerial_lut_desc desc;
  uint64_t bytes = 0;
  float* texels;
  double worst = 0, worst_s = 0;
  int k, c, failures = 0;
  if (aerial_context_create(NULL, &ctx) != AERIAL_OK) {
    fprintf(stderr, "texture: %s\n", aerial_last_error());
    return 1;
  }
  aerial_atmosphere_defaults(&atm);
  atm.turbidity = 3.2;
  atm.observer_height_m = 350.0;
  aerial_lut_desc_defaults(&desc);
  aerial_lut_size_bytes(&desc, &bytes);
  texels = (float*)malloc((size_t)bytes);
  if (!texels || aerial_lut_fill(ctx, &atm, &desc, texels, bytes) != AERIAL_OK) {
    fprintf(stderr, "texture: %s\n", aerial_last_error());
    return 1;
  }
  for (k = 0; k < 2000; ++k) {
    double s = desc.max_distance_m * pow((k + 0.37) / 2000.0, 2.0), gamma[3], u;
    /* the shader's mapping, written out: u = cbrt(s/s_max), texel centres at (i + 0.5)/W */
    u = (cbrt(s / desc.max_distance_m) * (desc.width - 1) + 0.5) / desc.width;
    if (aerial_attenuation_compute(ctx, &atm, 0.0, &s, 1, gamma) != AERIAL_OK) {
      fprintf(stderr, "texture: %s\n", aerial_last_error());
      return 1;
    }
    for (c = 0; c < 3; ++c) {
      double e = fabs(sample_linear(texels, desc.width, u, c) - gamma[c]);
      if (e > worst) {
        worst = e;
        worst_s = s;
      }
    }
  }
  if (worst > 1.0 / 1024) ++failures;
  {
    /* Eq. 16 for one pixel of a virtual object 8 km away */
    double s = 8000.0, g[3], object[3] = {0.20, 0.35, 0.10}, airlight[3] = {0.80, 0.85, 0.95};
    aerial_attenuation_compute(ctx, &atm, 0.0, &s, 1, g);
    printf("object at 8 km: (%.3f %.3f %.3f) -> (%.3f %.3f %.3f) through T = %.1f\n", object[0],
           object[1], object[2], object[0] * g[0] + airlight[0] * (1 - g[0]),
           object[1] * g[1] + airlight[1] * (1 - g[1]), object[2] * g[2] + airlight[2] * (1 - g[2]),
           atm.turbidity);
  }
  printf("LUT %dx1, 0-%.0f km: worst bilinear lookup error %.2e (x1024 = %.3f) at s = %.0f m\n",
         desc.width, desc.max_distance_m / 1000, worst, worst * 1024, worst_s);
  free(texels);
  aerial_context_destroy(ctx);
  return failures ? 1 : 0;
}
