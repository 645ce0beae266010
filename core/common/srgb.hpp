// sRGB transfer function (IEC 61966-2-1) and the Rec.709/sRGB primaries' XYZ matrices.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace aerial {

// IEC 61966-2-1: encoded V = kSrgbLinearSlope·L for L ≤ kSrgbLinearBelow, else
// (1 + kSrgbOffset)·L^(1/kSrgbGamma) − kSrgbOffset (the vector encode of core/render/srgb_codec
// derives its constants from these).
constexpr double kSrgbLinearSlope = 12.92;
constexpr double kSrgbLinearBelow = 0.0031308;  // linear breakpoint
constexpr double kSrgbEncodedBelow = 0.04045;   // the same breakpoint, encoded
constexpr double kSrgbOffset = 0.055;
constexpr double kSrgbGamma = 2.4;

inline double srgb_decode(double v) {
  return v <= kSrgbEncodedBelow ? v / kSrgbLinearSlope
                                : std::pow((v + kSrgbOffset) / (1 + kSrgbOffset), kSrgbGamma);
}
inline double srgb_encode(double v) {
  if (!(v > 0)) return 0.0;  // also maps NaN to 0
  if (v >= 1) return 1.0;
  return v <= kSrgbLinearBelow ? kSrgbLinearSlope * v
                               : (1 + kSrgbOffset) * std::pow(v, 1.0 / kSrgbGamma) - kSrgbOffset;
}

// 256-entry decode table for 8-bit input (exact to double rounding of the formula above).
const std::array<float, 256>& srgb_decode_table();

// Linear [0,1] → 8-bit sRGB, correctly rounded through a 4096-entry table + refinement.
std::uint8_t srgb_encode_u8(float linear);

// Rec.709 / sRGB primaries, D65 white (IEC 61966-2-1). Y row = luminance weights.
constexpr std::array<double, 9> kXyzFromLinearSrgb = {0.4124, 0.3576, 0.1805, 0.2126, 0.7152,
                                                      0.0722, 0.0193, 0.1192, 0.9505};
constexpr std::array<double, 9> kLinearSrgbFromXyz = {3.2406, -1.5372, -0.4986, -0.9689, 1.8758,
                                                      0.0415, 0.0557,  -0.2040, 1.0570};

}  // namespace aerial
