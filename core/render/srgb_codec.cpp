#include "core/render/srgb_codec.hpp"

#include <array>
#include <cstring>
#include <memory>

#include "core/common/srgb.hpp"

namespace aerial {

const SrgbEncodeTable& srgb_encode_table() {
  static const std::unique_ptr<SrgbEncodeTable> table = [] {
    auto t = std::make_unique<SrgbEncodeTable>();
    for (int b = 0; b < kSrgbEncodeBins; ++b) {
      const float start = static_cast<float>(b) / kSrgbEncodeBins;  // exact
      const float end = static_cast<float>(b + 1) / kSrgbEncodeBins;
      const std::uint8_t code = srgb_encode_u8(start);
      t->base[b] = code;
      t->threshold[b] = 2.0f;
      if (code == 255) continue;
      // The reference switches to code + 1 at the smallest float v with srgb_encode_u8(v) > code;
      // find it by bisection on the float bit pattern inside the bin (monotone, ≤ 23 steps).
      if (srgb_encode_u8(end) == code && b + 1 < kSrgbEncodeBins) continue;  // none in this bin
      float lo = start, hi = end;  // encode(lo) == code, encode(hi) > code
      if (b + 1 == kSrgbEncodeBins) hi = 1.0f;
      if (srgb_encode_u8(hi) == code) continue;
      while (true) {
        std::uint32_t lb, hb;
        std::memcpy(&lb, &lo, 4);
        std::memcpy(&hb, &hi, 4);
        if (hb - lb <= 1) break;
        const std::uint32_t mb = lb + (hb - lb) / 2;
        float mid;
        std::memcpy(&mid, &mb, 4);
        (srgb_encode_u8(mid) == code ? lo : hi) = mid;
      }
      t->threshold[b] = hi;
    }
    return t;
  }();
  return *table;
}

const float* linear_u8_decode_table() {
  static const std::array<float, 256> t = [] {
    std::array<float, 256> v{};
    for (int i = 0; i < 256; ++i) v[i] = static_cast<float>(i / 255.0);
    return v;
  }();
  return t.data();
}

}  // namespace aerial
