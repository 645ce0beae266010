// An exposure bracket as the tools library sees it: 8-bit frames of one moment, their usable
// codes, and the errors its C functions turn into status codes (tools/src/response_c_api.cpp).
#ifndef AERIAL_TOOLS_BRACKET_HPP
#define AERIAL_TOOLS_BRACKET_HPP

#include <array>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace aerial_tools {

constexpr int kCodes = 256;
using InverseTable = std::array<std::array<double, kCodes>, 3>;

struct Frame {
  const std::uint8_t* data = nullptr;
  int width = 0, height = 0;
  std::int64_t stride_bytes = 0;
  int channels = 3;
  std::uint8_t code(int x, int y, int c) const {
    return data[y * stride_bytes + static_cast<std::int64_t>(x) * channels + c];
  }
};

// Bad input (status 2) and data that cannot give an answer (status 3).
struct InvalidArgument : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct NoData : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <class E, class... A>
[[noreturn]] void fail(A&&... parts) {
  std::ostringstream s;
  (s << ... << parts);
  throw E(s.str());
}

// Codes in [dark, clip] are usable.
struct CodeRange {
  int dark = 10, clip = 245;
  bool usable(int code) const { return code >= dark && code <= clip; }
  // Debevec–Malik's hat: 0 outside the range, largest mid-range (in codes, + 1 so that the ends of
  // the range still count a little).
  double weight(int code) const {
    return usable(code) ? 1.0 + std::min(code - dark, clip - code) : 0.0;
  }
};

// Validates the frames (same size, 3 or 4 channels, data, stride) and the code range.
void check_bracket(const std::vector<Frame>& frames, const CodeRange& range);

}  // namespace aerial_tools

#endif
