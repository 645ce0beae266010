// The inverse response from a bracket with known exposure times, by OpenCV's photo module:
// Debevec & Malik 1997 (cv::CalibrateDebevec: a smooth log response by least squares over
// sampled pixels) or Robertson, Borman & Stevenson 2003 (cv::CalibrateRobertson: the response
// and the radiances alternately, maximum likelihood).
#ifndef AERIAL_TOOLS_KNOWN_EXPOSURE_HPP
#define AERIAL_TOOLS_KNOWN_EXPOSURE_HPP

#include <vector>

#include "bracket.hpp"

namespace aerial_tools {

enum class KnownExposureMethod { Debevec, Robertson };

// inverse: per channel, normalised to 1 at code 255 and made monotone; the exposures that go with
// it are the times over the longest time.
InverseTable calibrate_known_exposure(const std::vector<Frame>& frames,
                                      const std::vector<double>& exposure_times_s,
                                      KnownExposureMethod method);

}  // namespace aerial_tools

#endif
