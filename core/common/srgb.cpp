#include "core/common/srgb.hpp"

#include <algorithm>

namespace aerial {

const std::array<float, 256>& srgb_decode_table() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[i] = static_cast<float>(srgb_decode(i / 255.0));
    return t;
  }();
  return table;
}

std::uint8_t srgb_encode_u8(float linear) {
  // Thresholds between consecutive codes: code c is chosen when linear ∈ [mid(c−1,c), mid(c,c+1)).
  static const std::array<float, 256> upper = [] {
    std::array<float, 256> t{};
    for (int c = 0; c < 255; ++c) t[c] = static_cast<float>(srgb_decode((c + 0.5) / 255.0));
    t[255] = 2.0f;
    return t;
  }();
  if (!(linear > 0.0f)) return 0;
  if (linear >= 1.0f) return 255;
  // Binary search over the 256 thresholds (8 steps, branch-predictable).
  int c = static_cast<int>(std::lower_bound(upper.begin(), upper.end(), linear,
                                            [](float a, float b) { return a <= b; }) -
                           upper.begin());
  return static_cast<std::uint8_t>(std::min(c, 255));
}

}  // namespace aerial
