// Fuzz target: the attenuation and LUT entry points of the C ABI with arbitrary numbers. Every call
// returns a status; on AERIAL_OK every Γ is finite and in [0, 1].
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "aerial/aerial.h"

namespace {
[[noreturn]] void die(const char* what, const aerial_atmosphere& a, double e, double x) {
  std::fprintf(stderr,
               "fuzz_attenuation: %s: T=%.17g h0=%.17g model=%d elevation=%.17g value=%.17g\n",
               what, a.turbidity, a.observer_height_m, a.scattering_model, e, x);
  std::abort();
}
double take(const std::uint8_t*& p, std::size_t& n) {
  double v = 0;
  if (n >= sizeof v) {
    std::memcpy(&v, p, sizeof v);
    p += sizeof v;
    n -= sizeof v;
  }
  return v;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static aerial_context* ctx = [] {
    aerial_context* c = nullptr;
    aerial_context_create(nullptr, &c);
    return c;
  }();
  const std::uint8_t* p = data;
  std::size_t n = size;
  aerial_atmosphere atm;
  aerial_atmosphere_defaults(&atm);
  atm.turbidity = take(p, n);
  atm.observer_height_m = take(p, n);
  atm.scattering_model = static_cast<int32_t>(static_cast<std::int64_t>(take(p, n)) % 5);
  const double elevation = take(p, n);
  std::vector<double> s;
  while (n >= sizeof(double) && s.size() < 64) s.push_back(take(p, n));
  std::vector<double> g(3 * s.size() + 3, -1.0);
  if (aerial_attenuation_compute(ctx, &atm, elevation, s.data(), static_cast<int32_t>(s.size()),
                                 g.data()) == AERIAL_OK)
    for (std::size_t i = 0; i < 3 * s.size(); ++i)
      if (!(g[i] >= 0.0 && g[i] <= 1.0)) die("gamma outside [0,1]", atm, elevation, g[i]);
  aerial_lut_desc d;
  aerial_lut_desc_defaults(&d);
  d.width = 16;
  d.height = 4;
  d.layout = static_cast<int32_t>(s.size() % 4);
  d.max_distance_m = s.empty() ? 1.0 : s[0];
  d.turbidity_min = s.size() > 1 ? s[1] : 1.0;
  d.turbidity_max = s.size() > 2 ? s[2] : 20.0;
  d.elevation_min_rad = s.size() > 3 ? s[3] : 0.0;
  d.elevation_max_rad = s.size() > 4 ? s[4] : 1.0;
  std::vector<float> tex(16 * 4 * 4, -1.0f);
  std::uint64_t bytes = 0;
  if (aerial_lut_fill(ctx, &atm, &d, tex.data(), tex.size() * sizeof(float)) == AERIAL_OK &&
      aerial_lut_size_bytes(&d, &bytes) == AERIAL_OK)
    for (std::size_t i = 0; i < bytes / sizeof(float); ++i)
      if (const float t = tex[i]; !(t >= 0.0f && t <= 1.0f))
        die("LUT texel outside [0,1]", atm, d.max_distance_m, t);
  return 0;
}
