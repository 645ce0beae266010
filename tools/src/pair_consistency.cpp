#include "pair_consistency.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace aerial_tools {
namespace {

constexpr double kMadToSigma = 1.4826;  // σ of a normal distribution per median absolute deviation

double srgb_decode(int code) {
  const double v = code / 255.0;
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

double median(std::vector<double> v) {
  const std::size_t h = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + h, v.end());
  return v[h];
}

// 1.4826 · MAD(v) / |median(v)|, and the median.
double relative_spread(const std::vector<double>& v, double* mid) {
  const double m = median(v);
  std::vector<double> dev(v.size());
  std::transform(v.begin(), v.end(), dev.begin(), [m](double x) { return std::fabs(x - m); });
  *mid = m;
  return kMadToSigma * median(dev) / std::fabs(m);
}

}  // namespace

std::vector<PairConsistency> pair_consistency(const std::vector<Frame>& frames,
                                              const InverseTable& inverse,
                                              const std::vector<double>& exposure,
                                              const CodeRange& range, const std::uint8_t* mask,
                                              std::int64_t min_pixels) {
  std::vector<int> used;
  for (std::size_t q = 0; q < frames.size(); ++q)
    if (!std::isnan(exposure[q])) used.push_back(static_cast<int>(q));
  std::sort(used.begin(), used.end(), [&](int a, int b) { return exposure[a] < exposure[b]; });
  std::array<double, kCodes> srgb_log{};
  for (int k = 0; k < kCodes; ++k) srgb_log[k] = std::log(std::max(srgb_decode(k), 1e-300));
  std::vector<PairConsistency> out;
  const int W = frames[0].width, H = frames[0].height;
  for (std::size_t u = 0; u + 1 < used.size(); ++u) {
    const Frame &a = frames[used[u]], &b = frames[used[u + 1]];
    std::vector<double> lr, lr_srgb;
    std::int64_t pixels = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        if (mask && !mask[static_cast<std::int64_t>(y) * W + x]) continue;
        bool ok = true;
        for (int c = 0; c < 3 && ok; ++c)
          ok = range.usable(a.code(x, y, c)) && range.usable(b.code(x, y, c));
        if (!ok) continue;
        ++pixels;
        for (int c = 0; c < 3; ++c) {
          const int ca = a.code(x, y, c), cb = b.code(x, y, c);
          const double fa = inverse[c][ca], fb = inverse[c][cb];
          if (fa > 0 && fb > 0) lr.push_back(std::log(fb / fa));
          lr_srgb.push_back(srgb_log[cb] - srgb_log[ca]);
        }
      }
    if (pixels < min_pixels || lr.empty()) continue;
    PairConsistency p;
    p.shorter = used[u];
    p.longer = used[u + 1];
    p.pixels = pixels;
    double mid = 0, mid_srgb = 0;
    p.spread = relative_spread(lr, &mid);
    p.spread_srgb = relative_spread(lr_srgb, &mid_srgb);
    p.ratio = std::exp(mid);
    out.push_back(p);
  }
  return out;
}

}  // namespace aerial_tools
