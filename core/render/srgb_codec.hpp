// 8-bit sRGB ↔ linear float for the render kernels (docs/equations.md §4: 8-bit input is decoded,
// processed in linear, re-encoded). Decode is the 256-entry table of core/common/srgb.hpp. Encode
// is one table read with no search, indexed by the float's bits: [2^-13, 1) is cut into bins of
// 2^15 consecutive floats (256 per binade, 3328 in all); every bin holds at most one of the 255
// decision thresholds between consecutive codes (they are ≥ 3.0e-4 apart in value, ≥ 8.7e-3 apart
// near 1, where a bin is 2^-9 wide), so with entry = code of the bin's first float << 16 | the
// offset (in floats) of its threshold in the bin (0x8000: none),
//   code(v) = (entry >> 16) + (low 15 bits of v ≥ (entry & 0xFFFF))
// is exactly srgb_encode_u8(v) (a test checks it at every threshold, every bin edge and their
// float neighbours). Everything below 2^-13 (< the first threshold, 1.5e-4) encodes to 0. The
// table is 13 KB, one 32-bit read per lane: a vector gather in the AVX2 kernels. The AVX-512
// kernels compute the code instead (SrgbEncodePoly below) and read the table only for the lanes
// that computation cannot decide.
#pragma once

#include <cstdint>
#include <cstring>

#include "core/common/srgb.hpp"

namespace aerial {

constexpr std::uint32_t kSrgbEncodeLoBits = 0x39000000u;  // 2^-13
constexpr std::uint32_t kSrgbEncodeHiBits = 0x3F7FFFFFu;  // the largest float below 1
constexpr int kSrgbEncodeShift = 15;
constexpr int kSrgbEncodeBins =
    static_cast<int>(((kSrgbEncodeHiBits + 1) - kSrgbEncodeLoBits) >> kSrgbEncodeShift);
constexpr std::uint32_t kSrgbEncodeNoThreshold = 0x8000u;

struct SrgbEncodeTable {
  std::uint32_t entry[kSrgbEncodeBins];  // code << 16 | threshold offset in the bin
};

const SrgbEncodeTable& srgb_encode_table();

// The same encode for vector kernels without a table read per lane (gathers are slow on some
// CPUs: bench/render_bench BM_EncodeSrgb compares them). Above kSrgbPolyLinearBelow,
//   Y = 2^16·255·(1.055·x^(5/12) − 0.055) = scale[e]·P_j(m) − kSrgbPolyOffset,
// with x = 2^e·m, m ∈ [1, 2) (the mantissa bits under a zero exponent), j the top 4 bits of the
// mantissa, scale[e] = 2^16·255·1.055·2^(5e/12) and P_j a quadratic in m (the Chebyshev
// interpolant of m^(5/12) on [1 + j/16, 1 + (j + 1)/16): truncation error ≤ max|f‴|/3!·(h/2)³/2²
// = 4.9e-7 relative, 1.0e-4 codes in the top binade); below it Y = kSrgbPolyLinearScale·x.
// Coefficients and scales are looked up by single-register permutes (16 entries each) indexed by
// the float's own bits (32 intervals, read by two-register permutes, have an 8× smaller
// truncation error but need a second table register per lookup, which the kernels are short of).
// Y is the code in units of 2^-16 (a power-of-two scaling: the same roundings as in codes), so
// with w = round(Y) + 2^15 + G,
//   code = w >> 16 (byte 2 of w),
// which is srgb_encode_u8(x) unless the low 16 bits of w are < 2G, i.e. Y is within
// G = kSrgbPolyGuard units of a half-integer code: round(Y) errs by ≤ 7.6 units, truncation and
// float arithmetic together (SrgbEncodePoly.ErrsWithinTheGuardOnEveryFloat measures it over every
// float in [2^-13, 1) and prints it; with G = 4 the kernels' every-float test fails). Lanes inside
// the band (2G/2^16 ≈ 2.4e-4 of an image's lanes) take the table encode. A test runs the vector
// encode over every float in [2^-13, 1) and samples of all others against the table, so the guard
// is checked, not assumed.
constexpr int kSrgbPolyIntervalsLog2 = 4;  // intervals of m per binade: 16
struct SrgbEncodePoly {
  alignas(64) float coef[3][1 << kSrgbPolyIntervalsLog2];  // coef[k][j]: m^k's coefficient in P_j
  alignas(64) float scale[16];  // indexed by the low 4 bits of the biased exponent (114…126)
};
constexpr float kSrgbPolyOffset = static_cast<float>(65536.0 * 255.0 * kSrgbOffset);
constexpr float kSrgbPolyLinearScale = static_cast<float>(65536.0 * 255.0 * kSrgbLinearSlope);
constexpr float kSrgbPolyLinearBelow = static_cast<float>(kSrgbLinearBelow);
constexpr int kSrgbPolyGuard = 8;  // G, in units of 2^-16 codes
// The code word w = Y + 2^15 + G in one rounding: the offsets the polynomial (w = scale·P − this)
// and the linear segment (w = kSrgbPolyLinearScale·x + this) subtract and add.
constexpr float kSrgbWordOffset = kSrgbPolyOffset - (32768 + kSrgbPolyGuard);
constexpr float kSrgbWordLinearOffset = 32768 + kSrgbPolyGuard;

const SrgbEncodePoly& srgb_encode_poly();

// 8-bit linear (transfer = linear) → float: code / 255 (rounded once, from double).
const float* linear_u8_decode_table();

// Linear → 8-bit sRGB, correctly rounded like srgb_encode_u8; NaN and v ≤ 0 → 0, v ≥ 1 → 255.
inline std::uint8_t srgb_encode_fast(const SrgbEncodeTable& t, float v) {
  v = v > 0.0f ? v : 0.0f;  // NaN → 0
  std::uint32_t x;
  std::memcpy(&x, &v, sizeof x);
  x = x > kSrgbEncodeLoBits ? x : kSrgbEncodeLoBits;
  x = x < kSrgbEncodeHiBits ? x : kSrgbEncodeHiBits;
  const std::uint32_t e = t.entry[(x - kSrgbEncodeLoBits) >> kSrgbEncodeShift];
  const std::uint32_t low = x & ((1u << kSrgbEncodeShift) - 1);
  return static_cast<std::uint8_t>((e >> 16) + (low >= (e & 0xFFFFu) ? 1u : 0u));
}

// 8-bit linear (transfer = linear): v·255 rounded to nearest, clamped to [0, 255].
inline std::uint8_t linear_encode_u8(float v) {
  v = v > 0.0f ? v : 0.0f;
  v = v < 1.0f ? v : 1.0f;
  return static_cast<std::uint8_t>(static_cast<int>(v * 255.0f + 0.5f));
}

// n linear values → 8-bit codes, one at a time: srgb_encode_fast (srgb) or linear_encode_u8. The
// reference kernels' encode and the tail of the vector ones.
inline void encode_u8_scalar(const float* in, std::uint8_t* out, std::int64_t n, bool srgb) {
  const SrgbEncodeTable& enc = srgb_encode_table();
  for (std::int64_t i = 0; i < n; ++i)
    out[i] = srgb ? srgb_encode_fast(enc, in[i]) : linear_encode_u8(in[i]);
}

}  // namespace aerial
