// exp(x) for x ≤ 0 in float, written so compilers vectorise loops over it (no libm call, no
// branches): 2^n · e^r with n = round(x·log2 e) by the 1.5·2²³ trick, r = x − n·ln 2 split into
// two constants (Cody–Waite), e^r by a degree-6 Taylor polynomial on |r| ≤ ln2/2.
// Relative error ≤ 3e-7: polynomial remainder r⁷/7! ≤ 1.2e-7, plus six float roundings in the
// Horner steps and the reduction (≤ ~1.8e-7 together); 2^n is exact. A test checks the bound
// against std::exp over [−60, 0]. x below −60 returns exp(−60) ≈ 8.8e-27 rather than a smaller
// value: Γ never resolves that, and products with weights ≥ kMinWeight stay normal floats —
// denormal arithmetic takes a microcode assist on x86, many times the cost of a normal operation.
#pragma once

#include <cstdint>
#include <cstring>

namespace aerial {

constexpr float kFastExpFloor = -60.0f;
constexpr float kMinWeight = 1e-10f;  // callers drop weights below this (contribution < 1e-10)

inline float fast_exp_nonpositive(float x) {
  // The clamps vectorise (maxps/minps blends) only with -fno-trapping-math, which aerial_core is
  // built with (CMakeLists.txt): an ordered compare may raise FE_INVALID on NaN, and GCC will not
  // if-convert a possibly trapping compare otherwise.
  x = x < kFastExpFloor ? kFastExpFloor : x;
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
