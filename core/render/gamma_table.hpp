// Γ_c(s) (Eq. 17) tabulated in float for the CPU render kernels, indexed by the bits of s.
//
// Knots sit at the floats whose bit patterns are base + j·2^(23−k): 2^k knots per octave of
// distance, uniform in s inside each octave (a float's bits are piecewise linear in its value with
// breaks at powers of two), so the knot index and the interpolation weight come from integer ops
// on the float, with no log or search. Linear interpolation on a segment of width h ≤ s·2^−k
// errs by at most h²/8·|Γ''|; with Γ = Σ w_i exp(−β_i s), h²β²e^(−βs) ≤ 2^−2k·max x²e^−x
// = 2^−2k·4e^−2, so the error is ≤ 0.068·2^−2k = 1.7e-5 for k = 6, whatever the atmosphere —
// 60× inside the 1/1024 the renderer promises (a test holds it against the exact Eq. 17).
// Outside [distance_lo_m, distance_hi_m] the end knots are used: below lo, 1 − Γ < 1e-6; above hi,
// Γ < 1e-7 in every channel.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <functional>
#include <vector>

namespace aerial {

using GammaFunction = std::function<std::array<double, 3>(double distance_m)>;

class GammaTable {
 public:
  static constexpr int kKnotsPerOctaveLog2 = 6;
  static constexpr double kNearHaze = 1e-6;  // 1 − Γ below distance_lo_m in every channel
  static constexpr double kFarGamma = 1e-7;  // Γ above distance_hi_m in every channel

  GammaTable() = default;
  // Samples gamma (Γ_c(s) ∈ [0, 1], non-increasing, Γ(0) = 1) at the knots.
  explicit GammaTable(const GammaFunction& gamma);

  float distance_lo_m() const { return lo_; }
  float distance_hi_m() const { return hi_; }
  int knot_count() const { return static_cast<int>(knots_.size() / 4) - 1; }
  // For kernels that inline the lookup: knots (4 floats each), bits of lo and hi.
  const float* knots() const { return knots_.data(); }
  std::uint32_t lo_bits() const { return lo_bits_; }
  std::uint32_t hi_bits() const {
    std::uint32_t b;
    std::memcpy(&b, &hi_, sizeof b);
    return b;
  }
  static constexpr int kShift = 23 - kKnotsPerOctaveLog2;
  // Whether every channel's knots are non-increasing in distance (true of Eq. 17; the
  // constructor does not require it). Then Γ interpolated anywhere past knot j is ≤ knot j's
  // (lo + f·(hi − lo) with hi ≤ lo rounds to ≤ lo), which kernels use to bound a block's Γ.
  bool non_increasing() const { return non_increasing_; }

  // Interpolated Γ_r, Γ_g, Γ_b at distance s (any float ≥ 0, +inf allowed; NaN gives Γ(lo)).
  inline void lookup(float s, float* gamma_rgb) const {
    constexpr int kShift = 23 - kKnotsPerOctaveLog2;
    s = s > lo_ ? s : lo_;
    s = s < hi_ ? s : hi_;
    std::uint32_t bits;
    std::memcpy(&bits, &s, sizeof bits);
    const std::uint32_t offset = bits - lo_bits_;
    const std::uint32_t j = offset >> kShift;
    const float f = static_cast<float>(offset & ((1u << kShift) - 1)) * (1.0f / (1u << kShift));
    const float* k0 = knots_.data() + 4 * j;
    gamma_rgb[0] = k0[0] + f * (k0[4] - k0[0]);
    gamma_rgb[1] = k0[1] + f * (k0[5] - k0[1]);
    gamma_rgb[2] = k0[2] + f * (k0[6] - k0[2]);
  }

 private:
  std::vector<float> knots_;  // (Γ_r, Γ_g, Γ_b, 0) per knot, plus one duplicate past the end
  float lo_ = 1.0f, hi_ = 1.0f;
  std::uint32_t lo_bits_ = 0;
  bool non_increasing_ = true;
};

}  // namespace aerial
