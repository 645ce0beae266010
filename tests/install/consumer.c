#include <aerial/aerial.h>
#include <stdio.h>
int main(void) {
  aerial_context* ctx = NULL;
  aerial_atmosphere atm;
  double s = 1000.0, g[3];
  if (aerial_abi_version() != AERIAL_ABI_VERSION) return 2;
  aerial_atmosphere_defaults(&atm);
  if (aerial_context_create(NULL, &ctx) != AERIAL_OK) return 1;
  if (aerial_attenuation_compute(ctx, &atm, 0.0, &s, 1, g) != AERIAL_OK) return 1;
  aerial_context_destroy(ctx);
  printf("consumer: aerial %s, Γ(1 km) = %.4f %.4f %.4f\n", aerial_version_string(), g[0], g[1],
         g[2]);
  return (g[0] > 0 && g[0] < 1) ? 0 : 1;
}
