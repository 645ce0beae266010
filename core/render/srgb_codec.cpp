#include "core/render/srgb_codec.hpp"

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "core/common/srgb.hpp"

namespace aerial {
namespace {
constexpr double kPi = 3.141592653589793;
}  // namespace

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

const SrgbEncodePoly& srgb_encode_poly() {
  static const SrgbEncodePoly poly = [] {
    SrgbEncodePoly t{};
    constexpr int kDegree = 2;
    constexpr int kIntervals = 1 << kSrgbPolyIntervalsLog2;
    constexpr double kH = 1.0 / kIntervals;  // m ∈ [1 + j·kH, 1 + (j + 1)·kH)
    for (int j = 0; j < kIntervals; ++j) {
      // Interpolate m^(5/12) at the Chebyshev nodes of the interval, in Newton form, then expand
      // to monomials in m.
      double node[kDegree + 1], dd[kDegree + 1];
      for (int k = 0; k <= kDegree; ++k) {
        node[k] = 1 + j * kH + kH / 2 * (1 + std::cos(kPi * (k + 0.5) / (kDegree + 1)));
        dd[k] = std::pow(node[k], 1.0 / kSrgbGamma);
      }
      for (int l = 1; l <= kDegree; ++l)
        for (int k = kDegree; k >= l; --k) dd[k] = (dd[k] - dd[k - 1]) / (node[k] - node[k - l]);
      double mono[kDegree + 1] = {}, basis[kDegree + 1] = {1.0};  // basis: Π_{i<k} (m − node_i)
      for (int k = 0; k <= kDegree; ++k) {
        for (int i = 0; i <= kDegree; ++i) mono[i] += dd[k] * basis[i];
        for (int i = kDegree; i >= 0; --i)
          basis[i] = (i > 0 ? basis[i - 1] : 0.0) - node[k] * basis[i];
      }
      for (int k = 0; k <= kDegree; ++k) t.coef[k][j] = static_cast<float>(mono[k]);
    }
    for (int b = 112; b < 128; ++b)  // biased exponents; 114…126 occur
      t.scale[b & 15] = static_cast<float>(65536.0 * 255.0 * (1 + kSrgbOffset) *
                                           std::pow(2.0, (b - 127) / kSrgbGamma));
    return t;
  }();
  return poly;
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
