// Airlight I∞,c (paper Sect. 2.4, Eq. 16): the sky's colour at the horizon, where the path through
// the atmosphere is longest. The paper takes the brightest sky pixel near the horizon; a single
// pixel is at the mercy of noise, a specular glint or the sun, so here it is a high percentile
// (per channel) of the sky pixels in the band from elevation 0 to band_rad.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/camera/camera_profile.hpp"
#include "core/camera/projection.hpp"
#include "core/common/image_view.hpp"

namespace aerial {

// Reads `samples` random pixels of the band (directions uniform in solid angle, mapped through the
// projection; deterministic for a seed). mask: optional R8 (0 = not sky). NoData when no drawn
// direction lands in the frame. percentile ∈ (0, 100].
std::array<double, 3> estimate_airlight(const ImageView& frame, const Projector& projector,
                                        double band_rad, double percentile,
                                        const ImageView* mask = nullptr, int samples = 1024,
                                        std::uint64_t seed = 1);

// The same with each pixel linearised through a camera profile (core/camera/camera_profile.hpp:
// black level, inverse response, vignetting; a pixel it clips is left out) instead of the
// frame's transfer decode; profile nullptr: estimate_airlight.
std::array<double, 3> estimate_airlight_through(const ImageView& frame, const Projector& projector,
                                                double band_rad, double percentile,
                                                const ImageView* mask, int samples,
                                                std::uint64_t seed, const CameraProfile* profile);

// Per-azimuth ring: sector k centred at azimuth 2πk/count; sectors without band pixels get the
// overall value. out has count×3 values.
std::vector<double> estimate_airlight_ring(const ImageView& frame, const Projector& projector,
                                           double band_rad, double percentile, int count,
                                           const ImageView* mask = nullptr, int samples = 1024,
                                           std::uint64_t seed = 1);

}  // namespace aerial
