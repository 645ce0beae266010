// Sun detection in a sky frame: the centroid of the saturated disk (8-bit frames with clipped
// pixels), else of the brightest blob (pixels within 90 % of the peak luminance), restricted to
// a 10° cap around the brightest pixel so that a bright cloud elsewhere does not pull the centroid.
//
// Confidence ∈ [0, 1] = compactness × contrast: compactness = 1 − (angular RMS radius of the blob /
// 8°), clamped; contrast = (peak / median sky luminance − 1.5) / 4, clamped. A clear sun in a
// clear sky gives ≈ 1; an overcast frame (no compact bright spot) gives ≈ 0.
#pragma once

#include "core/camera/projection.hpp"
#include "core/common/image_view.hpp"

namespace aerial {

struct SunDetection {
  Direction sun;
  double confidence = 0;
  bool saturated = false;  // the disk was found as clipped pixels
};

// Visits at most ~262144 pixels (a regular sub-grid of larger frames). NoData when no pixel above
// the horizon is in view or the frame is uniformly dark.
SunDetection detect_sun(const ImageView& frame, const Projector& projector,
                        double saturation_level = 0.98);

}  // namespace aerial
