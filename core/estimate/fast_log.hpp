// log(x) for finite x > 0 in double, branch-free so that loops over it vectorise (the turbidity
// scan evaluates one log per sample and grid point; libm's log was a third of a fit's time).
// x = 2^e·m with m ∈ [√½, √2) (exponent bits, renormalised), log m = 2·atanh(s), s = (m−1)/(m+1),
// |s| ≤ 0.1716, by the odd series to s¹¹: the remainder 2·s¹³/13 / (1 − s²) ≤ 2.5e-11 absolute.
// Only the coarse scan uses it (basin selection); LM and residuals use std::log. A test checks the
// bound against std::log over 1e-300…1e300.
#pragma once

#include <cstdint>
#include <cstring>

namespace aerial {

constexpr double kFastLogAbsError = 3e-11;

inline double fast_log_positive(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  // Exponent relative to [√½, √2): subtract the bits of √½ so that mantissas ≥ √2 carry into e.
  constexpr std::uint64_t kSqrtHalfBits = 0x3FE6A09E667F3BCDull;
  const std::int64_t e =
      static_cast<std::int64_t>(bits - kSqrtHalfBits) >> 52;  // arithmetic shift: floor
  const std::uint64_t mbits = bits - (static_cast<std::uint64_t>(e) << 52);
  double m;
  std::memcpy(&m, &mbits, sizeof m);
  const double s = (m - 1.0) / (m + 1.0), s2 = s * s;
  double p = 1.0 / 11.0;
  p = p * s2 + 1.0 / 9.0;
  p = p * s2 + 1.0 / 7.0;
  p = p * s2 + 1.0 / 5.0;
  p = p * s2 + 1.0 / 3.0;
  p = p * s2 + 1.0;
  return static_cast<double>(e) * 0.69314718055994530942 + 2.0 * s * p;
}

}  // namespace aerial
