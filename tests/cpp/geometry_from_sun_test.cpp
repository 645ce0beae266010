// A fisheye's geometry from suns with their times: a known camera (off-centre, scale, north,
// mirrored or not) seen over a day is recovered, and a clock off by whole hours comes out as that
// offset rather than as a moved lens centre.
#include "core/sun/geometry_from_sun.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/common/error.hpp"
#include "core/estimate/random.hpp"
#include "core/sun/solar_position.hpp"
#include "core/sun/utc_time.hpp"

namespace aerial {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The Wolf camera of ../shared/data/cam (pyclamster): 1920², centre (959.4, 955.6), 11.816 px/deg,
// the image angle clockwise from up = 344.53° − azimuth (a mirror image of a map), at 53.998 N,
// 9.567 E. Suns every 20 minutes over a clear day, with ±noise_px of labelling noise.
std::vector<SunFix> wolf_day(bool mirrored, double noise_px, int clock_offset_h) {
  Projection p;
  p.width = p.height = 1920;
  p.center_offset_px = {959.4 - 960, 955.6 - 960};
  p.fov_rad = 2 * 960 / (11.816 / kDeg);
  p.north_rad = 344.53 * kDeg;
  p.mirrored = mirrored;
  const Projector proj(p);
  SplitMix64 rng(3);
  std::vector<SunFix> out;
  const double t0 = parse_utc_iso8601("2016-05-30T08:40:00Z");
  for (int k = 0; k < 16; ++k) {
    SolarQuery q;
    q.unix_time_s = t0 + k * 1200.0;
    q.latitude_deg = 53.99777;
    q.longitude_deg = 9.56673;
    const SolarPosition s = solar_position(q);
    double x, y;
    EXPECT_TRUE(proj.direction_to_pixel({s.apparent_zenith_rad, s.azimuth_rad}, &x, &y));
    // The camera's clock: UTC − offset (a clock at UTC+1 reads one hour ahead: offset −1).
    out.push_back({q.unix_time_s - clock_offset_h * 3600.0, x + noise_px * (2 * rng.uniform() - 1),
                   y + noise_px * (2 * rng.uniform() - 1)});
  }
  return out;
}

GeometryFromSunOptions wolf_options() {
  GeometryFromSunOptions o;
  o.latitude_deg = 53.99777;
  o.longitude_deg = 9.56673;
  o.width = o.height = 1920;
  return o;
}

TEST(GeometryFromSun, RecoversTheCameraAndItsHandedness) {
  for (bool mirrored : {false, true}) {
    const GeometryFromSun g = fit_geometry_from_sun(wolf_day(mirrored, 0, 0), wolf_options());
    EXPECT_EQ(g.projection.mirrored, mirrored);
    EXPECT_EQ(g.clock_offset_h, 0);
    // Exact fixes: the fit's own convergence (1e-12 relative steps) bounds the error.
    EXPECT_NEAR(g.projection.center_offset_px[0], 959.4 - 960, 1e-6);
    EXPECT_NEAR(g.projection.center_offset_px[1], 955.6 - 960, 1e-6);
    EXPECT_NEAR(g.pixels_per_rad, 11.816 / kDeg, 1e-6);
    EXPECT_NEAR(g.projection.north_rad, 344.53 * kDeg, 1e-9);
    EXPECT_LT(g.rms_px, 1e-6);
  }
}

TEST(GeometryFromSun, LabellingNoiseStaysInTheResidual) {
  // ±3 px labels (a hand-labelled bloomed sun): the sun is predicted to within the labels' own
  // scatter (uniform ±3 px per coordinate: RMS distance √(2·3²/3) ≈ 2.45 px), well under 0.5°.
  const GeometryFromSun g = fit_geometry_from_sun(wolf_day(true, 3, 0), wolf_options());
  EXPECT_LT(g.rms_px, 2.45 * 1.2);
  EXPECT_LT(g.rms_rad, 0.5 * kDeg);
  EXPECT_NEAR(g.projection.center_offset_px[0], -0.6, 3.0);
  EXPECT_NEAR(g.projection.north_rad, 344.53 * kDeg, 0.5 * kDeg);
}

TEST(GeometryFromSun, AClockOffByAnHourIsAnOffsetNotALensShift) {
  // Times read one hour ahead (a UTC+1 clock read as UTC): the offset −1 h is found and the
  // centre stays where it is.
  const GeometryFromSun g = fit_geometry_from_sun(wolf_day(true, 0, -1), wolf_options());
  EXPECT_EQ(g.clock_offset_h, -1);
  EXPECT_NEAR(g.projection.center_offset_px[0], 959.4 - 960, 1e-6);
  EXPECT_LT(g.rms_px, 1e-6);
}

TEST(GeometryFromSun, TooFewFixesAreRefused) {
  std::vector<SunFix> f = wolf_day(false, 0, 0);
  f.resize(3);
  EXPECT_THROW(fit_geometry_from_sun(f, wolf_options()), Error);
}

}  // namespace
}  // namespace aerial
