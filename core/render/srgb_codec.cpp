#include "core/render/srgb_codec.hpp"

#include <array>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "core/common/srgb.hpp"

namespace aerial {

const SrgbEncodeTable& srgb_encode_table() {
  static const std::unique_ptr<SrgbEncodeTable> table = [] {
    auto t = std::make_unique<SrgbEncodeTable>();
    auto code_of = [](std::uint32_t bits) {
      float v;
      std::memcpy(&v, &bits, 4);
      return srgb_encode_u8(v);
    };
    for (int b = 0; b < kSrgbEncodeBins; ++b) {
      const std::uint32_t first =
          kSrgbEncodeLoBits + (static_cast<std::uint32_t>(b) << kSrgbEncodeShift);
      const std::uint32_t last = first + (1u << kSrgbEncodeShift) - 1;
      const std::uint8_t code = code_of(first);
      std::uint32_t offset = kSrgbEncodeNoThreshold;
      if (code_of(last) != code) {
        // The design holds at most one threshold per bin (see the header); a violation would make
        // the table wrong, so it stops the program at its first use instead.
        if (code_of(last) != code + 1) std::abort();
        std::uint32_t lo = first, hi = last;  // code(lo) == code, code(hi) == code + 1
        while (hi - lo > 1) {
          const std::uint32_t mid = lo + (hi - lo) / 2;
          (code_of(mid) == code ? lo : hi) = mid;
        }
        offset = hi - first;
      }
      t->entry[b] = (static_cast<std::uint32_t>(code) << 16) | offset;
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
