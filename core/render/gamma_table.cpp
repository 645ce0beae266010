#include "core/render/gamma_table.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"

namespace aerial {

namespace {
double min_channel(const std::array<double, 3>& g) { return std::min({g[0], g[1], g[2]}); }
double max_channel(const std::array<double, 3>& g) { return std::max({g[0], g[1], g[2]}); }
}  // namespace

GammaTable::GammaTable(const GammaFunction& gamma) {
  // Octave range: lo = 2^e_lo with 1 − Γ(lo) < kNearHaze, hi = 2^e_hi with Γ(hi) < kFarGamma.
  // Powers of two keep the knots on float-bit boundaries. e ∈ [−40, 60] bounds the search for
  // any atmosphere the models accept (β ∈ ~[1e-7, 1] per metre).
  int e_lo = 0;
  while (e_lo > -40 && 1.0 - min_channel(gamma(std::ldexp(1.0, e_lo))) >= kNearHaze) --e_lo;
  int e_hi = 0;
  while (e_hi < 60 && max_channel(gamma(std::ldexp(1.0, e_hi))) >= kFarGamma) ++e_hi;
  if (e_hi <= e_lo) e_hi = e_lo + 1;
  lo_ = std::ldexp(1.0f, e_lo);
  hi_ = std::ldexp(1.0f, e_hi);
  std::memcpy(&lo_bits_, &lo_, sizeof lo_bits_);
  const int knots = (e_hi - e_lo) * (1 << kKnotsPerOctaveLog2) + 1;
  knots_.assign(4 * (knots + 1), 0.0f);
  for (int j = 0; j < knots; ++j) {
    const std::uint32_t bits =
        lo_bits_ + (static_cast<std::uint32_t>(j) << (23 - kKnotsPerOctaveLog2));
    float s;
    std::memcpy(&s, &bits, sizeof s);
    const std::array<double, 3> g = gamma(s);
    for (int c = 0; c < 3; ++c) {
      if (!(g[c] >= 0.0 && g[c] <= 1.0))
        fail(ErrorKind::InvalidArgument, "gamma(", s, " m)[", c, "] = ", g[c],
             ": attenuation must be in [0, 1]");
      knots_[4 * j + c] = static_cast<float>(g[c]);
    }
  }
  std::copy_n(knots_.begin() + 4 * (knots - 1), 4, knots_.begin() + 4 * knots);  // j + 1 at hi
  for (int j = 0; j + 1 < knots; ++j)
    for (int c = 0; c < 3; ++c)
      if (knots_[4 * (j + 1) + c] > knots_[4 * j + c]) non_increasing_ = false;
}

}  // namespace aerial
