// exp(x) for x ≤ 0 in float, written so compilers vectorise loops over it (no libm call, no
// branches): 2^n · e^r with n = round(x·log2 e) by the 1.5·2²³ trick, r = x − n·ln 2 split into
// two constants (Cody–Waite), e^r by a degree-6 Taylor polynomial on |r| ≤ ln2/2.
// Relative error ≤ 3e-7: polynomial remainder r⁷/7! ≤ 1.2e-7, plus six float roundings in the
// Horner steps and the reduction (≤ ~1.8e-7 together); 2^n is exact. A test checks the bound
// against std::exp over [−87, 0]. x below −87 returns exp(−87) ≈ 1.6e-38 (not 0): Γ users see
// no difference, and it avoids denormals.
#pragma once

#include <cstdint>
#include <cstring>

namespace aerial {

inline float fast_exp_nonpositive(float x) {
  x = x < -87.0f ? -87.0f : x;
  x = x > 0.0f ? 0.0f : x;
  const float kLog2e = 1.44269504088896341f;
  const float kRound = 12582912.0f;  // 1.5·2²³: adding it rounds to an integer
  const float n = (x * kLog2e + kRound) - kRound;
  const float r = (x - n * 0.693145751953125f) - n * 1.42860682030941723212e-6f;
  float p = 1.0f / 720.0f;
  p = p * r + 1.0f / 120.0f;
  p = p * r + 1.0f / 24.0f;
  p = p * r + 1.0f / 6.0f;
  p = p * r + 0.5f;
  p = p * r + 1.0f;
  p = p * r + 1.0f;
  const std::int32_t bits = (static_cast<std::int32_t>(n) + 127) << 23;
  float scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return p * scale;
}

}  // namespace aerial
