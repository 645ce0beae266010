// How constant a bracket's exposure ratios are across the frame once linearised: for each pair of
// frames adjacent in exposure, the pixel-wise ratio of the linearised codes over the pixels usable
// in both (all channels), its median and its spread. A right response makes the ratio the same
// for dark and bright pixels alike; a wrong one (the sRGB decode of a camera that is not sRGB)
// makes it drift with brightness.
//
// The spread is 1.4826 × the median absolute deviation of ln r over |median ln r|: the robust σ of
// the log ratio in units of the log ratio itself. A bracket gives the response only up to an
// exponent g (f^g, ratios R^g), which scales ln r and its σ alike: this ratio of the two is the
// same for every g, so that responses of different exponents (the recovered one, the sRGB decode)
// can be compared.
#ifndef AERIAL_TOOLS_PAIR_CONSISTENCY_HPP
#define AERIAL_TOOLS_PAIR_CONSISTENCY_HPP

#include <cstdint>
#include <vector>

#include "bracket.hpp"

namespace aerial_tools {

struct PairConsistency {
  int shorter = 0, longer = 0;  // frame indices
  std::int64_t pixels = 0;
  double ratio = 0;        // median linearised ratio, longer / shorter
  double spread = 0;       // with the given inverse response
  double spread_srgb = 0;  // with the sRGB decode (IEC 61966-2-1), for comparison
};

// exposure: per frame (NaN: left out); pairs with fewer than min_pixels common usable pixels are
// not listed.
std::vector<PairConsistency> pair_consistency(const std::vector<Frame>& frames,
                                              const InverseTable& inverse,
                                              const std::vector<double>& exposure,
                                              const CodeRange& range, const std::uint8_t* mask,
                                              std::int64_t min_pixels);

}  // namespace aerial_tools

#endif
