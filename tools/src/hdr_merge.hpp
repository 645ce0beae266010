// The weighted merge of a bracket into linear radiance (Debevec & Malik 1997, Eq. 6 with the
// tabulated inverse response): per pixel and channel, Σ_q w(M_q) f(M_q)/e_q / Σ_q w(M_q), w the
// hat over the usable codes (CodeRange::weight), so clipped and near-black codes do not count and
// codes near either end count little. No usable code in any frame: NaN (nothing was measured).
#ifndef AERIAL_TOOLS_HDR_MERGE_HPP
#define AERIAL_TOOLS_HDR_MERGE_HPP

#include <cstdint>
#include <vector>

#include "bracket.hpp"

namespace aerial_tools {

// out: width × height × 3 floats; returns the count of pixel channels no frame measured.
std::int64_t merge_hdr(const std::vector<Frame>& frames, const InverseTable& inverse,
                       const std::vector<double>& exposure, const CodeRange& range, float* out);

}  // namespace aerial_tools

#endif
