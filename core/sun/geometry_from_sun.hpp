// A fisheye's geometry from the sun: given frames with their time, the observer's place and the
// sun's pixel in each (found or hand-labelled), fit the optical centre, the scale (equidistant,
// r = k·θ), north and the handedness, and the camera clock's offset in whole hours.
//
// For each handedness and each whole-hour clock offset in [−max_clock_offset_h, +max], the sun's
// direction at (time + offset) comes from the solar position (apparent zenith: the sun is seen
// refracted), and Gauss–Newton over (cx, cy, k, north) — started from the image centre, the median
// of r/θ and the circular mean of the azimuth offsets — minimises the pixel residuals. The lowest
// RMS wins. A clock off by whole hours then comes out as that offset, not as a lens centre moved
// to make the wrong suns fit (the pyclamster names are UTC+1: read as UTC they are such a case).
// Needs at least 4 fixes (4 unknowns per offset, 2 residuals each) spread over the sky.
#pragma once

#include <vector>

#include "core/camera/projection.hpp"

namespace aerial {

struct SunFix {
  double unix_time_s = 0;  // the frame's time as its clock gives it (UTC seconds)
  double x = 0, y = 0;     // the sun's pixel (continuous: pixel centres at integer + 0.5)
};

struct GeometryFromSunOptions {
  double latitude_deg = 0, longitude_deg = 0, elevation_m = 0;
  int width = 0, height = 0;    // the frames' size
  int max_clock_offset_h = 14;  // offsets searched: −14..+14 h covers every time zone
};

struct GeometryFromSun {
  Projection projection;      // equidistant fisheye: centre offset, radius and fov, north, mirrored
  double pixels_per_rad = 0;  // k of r = k·θ
  int clock_offset_h = 0;     // add to the frames' clock to get UTC
  double rms_px = 0;          // RMS distance of the predicted sun from the fixes
  double rms_rad = 0;         // the same as an angle (rms_px / k)
  int fixes = 0;
};

// InvalidArgument (naming the field) for fewer than 4 fixes, non-finite values, a size ≤ 0 or an
// offset range outside [0, 24]; NoData when no offset gives a sun above the horizon at every fix.
GeometryFromSun fit_geometry_from_sun(const std::vector<SunFix>& fixes,
                                      const GeometryFromSunOptions& options);

}  // namespace aerial
