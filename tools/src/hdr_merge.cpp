#include "hdr_merge.hpp"

#include <cmath>
#include <limits>

namespace aerial_tools {

std::int64_t merge_hdr(const std::vector<Frame>& frames, const InverseTable& inverse,
                       const std::vector<double>& exposure, const CodeRange& range, float* out) {
  check_bracket(frames, range);
  if (exposure.size() != frames.size())
    fail<InvalidArgument>("exposure: ", exposure.size(), " values for ", frames.size(), " frames");
  std::vector<int> used;
  for (std::size_t q = 0; q < frames.size(); ++q) {
    if (std::isnan(exposure[q])) continue;  // a frame left out of the calibration
    if (!(exposure[q] > 0) || !std::isfinite(exposure[q]))
      fail<InvalidArgument>("exposure[", q, "] = ", exposure[q], ": must be positive (or NaN)");
    used.push_back(static_cast<int>(q));
  }
  if (used.empty()) fail<NoData>("exposure: every frame's exposure is NaN (none to merge)");
  for (int c = 0; c < 3; ++c)
    for (int k = 1; k < kCodes; ++k)
      if (!(inverse[c][k] >= inverse[c][k - 1]) || !std::isfinite(inverse[c][k]))
        fail<InvalidArgument>("inverse[", c, "][", k, "] = ", inverse[c][k],
                              ": the inverse response must be finite and non-decreasing");
  // Per frame and code: w and w·f/e.
  std::vector<std::array<std::array<double, kCodes>, 3>> wf(used.size());
  std::array<double, kCodes> w{};
  for (int k = 0; k < kCodes; ++k) w[k] = range.weight(k);
  for (std::size_t u = 0; u < used.size(); ++u)
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < kCodes; ++k) wf[u][c][k] = w[k] * inverse[c][k] / exposure[used[u]];
  const int W = frames[0].width, H = frames[0].height;
  std::int64_t unmeasured = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      for (int c = 0; c < 3; ++c) {
        double num = 0, den = 0;
        for (std::size_t u = 0; u < used.size(); ++u) {
          const int code = frames[used[u]].code(x, y, c);
          num += wf[u][c][code];
          den += w[code];
        }
        float v = std::numeric_limits<float>::quiet_NaN();
        if (den > 0)
          v = static_cast<float>(num / den);
        else
          ++unmeasured;
        out[(static_cast<std::int64_t>(y) * W + x) * 3 + c] = v;
      }
  return unmeasured;
}

}  // namespace aerial_tools
