// 8-bit sRGB ↔ linear float for the render kernels (docs/equations.md §4: 8-bit input is decoded, processed in
// linear, re-encoded). Decode is the 256-entry table of core/common/srgb.hpp. Encode is a table
// lookup with no search: the linear range [0, 1] is cut into kSrgbEncodeBins equal bins; every bin
// holds at most one of the 255 decision thresholds between consecutive codes (the thresholds are
// ≥ 1/(255·12.92) ≈ 3.0e-4 apart, a bin is 1/4096 ≈ 2.4e-4 wide), so
//   code(v) = base[bin] + (v ≥ threshold[bin])
// is exactly srgb_encode_u8(v) (a test checks it at every threshold and its float neighbours).
#pragma once

#include <cstdint>

namespace aerial {

constexpr int kSrgbEncodeBins = 4096;

struct SrgbEncodeTable {
  float threshold[kSrgbEncodeBins];  // first v in the bin that takes base + 1 (2.0f if none)
  std::uint8_t base[kSrgbEncodeBins];
};

const SrgbEncodeTable& srgb_encode_table();

// 8-bit linear (transfer = linear) → float: code / 255 (rounded once, from double).
const float* linear_u8_decode_table();

// Linear → 8-bit sRGB, correctly rounded like srgb_encode_u8; NaN and v ≤ 0 → 0, v ≥ 1 → 255.
inline std::uint8_t srgb_encode_fast(const SrgbEncodeTable& t, float v) {
  v = v > 0.0f ? v : 0.0f;  // NaN → 0
  v = v < 1.0f ? v : 1.0f;
  int bin = static_cast<int>(v * static_cast<float>(kSrgbEncodeBins));  // exact: power-of-2 scale
  bin = bin < kSrgbEncodeBins - 1 ? bin : kSrgbEncodeBins - 1;
  return static_cast<std::uint8_t>(t.base[bin] + (v >= t.threshold[bin] ? 1 : 0));
}

// 8-bit linear (transfer = linear): v·255 rounded to nearest, clamped to [0, 255].
inline std::uint8_t linear_encode_u8(float v) {
  v = v > 0.0f ? v : 0.0f;
  v = v < 1.0f ? v : 1.0f;
  return static_cast<std::uint8_t>(static_cast<int>(v * 255.0f + 0.5f));
}

}  // namespace aerial
