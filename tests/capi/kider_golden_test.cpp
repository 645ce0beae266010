// Measured skies as golden data: the 15 captures of Kider et al. 2014 (tests/data/kider,
// one clear morning, 81 scanner directions each), estimated through the C ABI as a user would:
// every direction, the sun from the library's SPA at the capture's UTC time, azimuth refinement and
// the default robust mode, for both sky models. The independent scipy fit of the same data is
// compared in bindings/python/tests/test_kider_golden.py; here the morning's consistency is held:
//   - Preetham: sd of T over the morning ≤ 0.05 (the scatter of an independent log fit is 0.03);
//   - both models: sd of attenuation_turbidity ≤ 0.05, and the two models' attenuation_turbidity
//     within 0.15 on every capture (the haze an app renders must not depend much on its sky model);
//   - no capture is flagged as a poor fit (the morning is clear; both models fit it to ~12 % RMS).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "aerial/aerial.h"

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kLatitudeDeg = 42.443449;  // Rhodes Hall, Cornell (tests/data/kider/README.md)
constexpr double kLongitudeDeg = -76.481962;
constexpr double kElevationM = 250.0;

struct Capture {
  std::string file, utc;
  std::vector<aerial_direction> directions;
  std::vector<double> luminance;
};

std::string data_dir() { return std::string(AERIAL_SOURCE_DIR) + "/tests/data/kider/"; }

std::vector<Capture> load_captures() {
  std::vector<Capture> out;
  std::ifstream manifest(data_dir() + "manifest.csv");
  std::string line;
  std::getline(manifest, line);  // header
  while (std::getline(manifest, line)) {
    if (line.empty()) continue;
    Capture c;
    const auto comma = line.find(',');
    c.file = line.substr(0, comma);
    c.utc = line.substr(comma + 1);
    std::ifstream f(data_dir() + c.file);
    std::string row;
    std::getline(f, row);  // index,azimuth_deg,zenith_deg,X,Y,Z
    while (std::getline(f, row)) {
      std::stringstream ss(row);
      std::string cell;
      std::vector<double> v;
      while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
      if (v.size() < 6) continue;
      c.directions.push_back({v[2] * kDeg, v[1] * kDeg});
      c.luminance.push_back(v[4]);
    }
    out.push_back(c);
  }
  return out;
}

aerial_direction spa_sun(const std::string& utc) {
  aerial_sun_query q;
  aerial_sun_query_defaults(&q);
  EXPECT_EQ(aerial_utc_parse(utc.c_str(), &q.unix_time_s), AERIAL_OK) << utc;
  q.latitude_deg = kLatitudeDeg;
  q.longitude_deg = kLongitudeDeg;
  q.elevation_m = kElevationM;
  aerial_sun_position p;
  aerial_sun_position_defaults(&p);
  EXPECT_EQ(aerial_sun_position_compute(&q, &p), AERIAL_OK) << aerial_last_error();
  return {p.apparent_zenith_rad, p.azimuth_rad};
}

double sd(const std::vector<double>& v) {
  double m = 0, s = 0;
  for (double x : v) m += x;
  m /= v.size();
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}

double wrap_deg(double d) {
  while (d > 180) d -= 360;
  while (d < -180) d += 360;
  return d;
}

TEST(KiderGolden, BothModelsAgreeOverTheMorning) {
  const std::vector<Capture> captures = load_captures();
  ASSERT_EQ(captures.size(), 15u) << "tests/data/kider/manifest.csv";
  std::vector<double> t_p, t_h, at_p, at_h;
  std::printf(
      "Kider et al. 2014, 2013-05-27 (81 directions, SPA sun, refine_sun azimuth, robust auto)\n");
  std::printf(
      "  capture | Preetham T  sigma  rms    dAz   inl  flags | Hosek-Wilkie T  sigma  rms"
      "    dAz  inl  att.T  flags\n");
  for (const Capture& c : captures) {
    ASSERT_EQ(c.directions.size(), 81u) << c.file;
    const aerial_direction sun = spa_sun(c.utc);
    aerial_estimate_result r[2];
    for (int m = 0; m < 2; ++m) {
      aerial_estimate_options o;
      aerial_estimate_options_defaults(&o);
      // The sun comes from time and place: its elevation is right, the sky's azimuth is not
      // (tests/data/kider/README.md), so only the azimuth is refined.
      o.refine_sun = AERIAL_REFINE_SUN_AZIMUTH;
      o.sky_model = m == 0 ? AERIAL_SKY_MODEL_PREETHAM : AERIAL_SKY_MODEL_HOSEK_WILKIE;
      aerial_estimate_result_defaults(&r[m]);
      ASSERT_EQ(aerial_turbidity_estimate_samples(c.directions.data(), c.luminance.data(),
                                                  static_cast<int32_t>(c.luminance.size()), sun, &o,
                                                  &r[m]),
                AERIAL_OK)
          << c.file << ": " << aerial_last_error();
      EXPECT_EQ(r[m].sky_model, o.sky_model);
      EXPECT_TRUE(r[m].flags & AERIAL_ESTIMATE_SUN_REFINED);
      EXPECT_FALSE(r[m].flags & AERIAL_ESTIMATE_POOR_FIT) << c.file << " model " << m;
    }
    EXPECT_EQ(r[0].attenuation_turbidity, r[0].turbidity);  // Preetham: the same quantity
    t_p.push_back(r[0].turbidity), at_p.push_back(r[0].attenuation_turbidity);
    t_h.push_back(r[1].turbidity), at_h.push_back(r[1].attenuation_turbidity);
    // The haze must not depend much on the sky model an app picked.
    EXPECT_NEAR(r[1].attenuation_turbidity, r[0].attenuation_turbidity, 0.15) << c.file;
    std::printf(
        "  %s |  %6.3f  %6.3f  %5.3f  %5.1f  %2d  0x%03x |  %6.3f  %6.3f  %5.3f  %5.1f  %2d  "
        "%5.3f  0x%03x\n",
        c.file.substr(11, 5).c_str(), r[0].turbidity, r[0].turbidity_sigma, r[0].residual_rms,
        wrap_deg((r[0].sun.azimuth_rad - sun.azimuth_rad) / kDeg), r[0].inliers, r[0].flags,
        r[1].turbidity, r[1].turbidity_sigma, r[1].residual_rms,
        wrap_deg((r[1].sun.azimuth_rad - sun.azimuth_rad) / kDeg), r[1].inliers,
        r[1].attenuation_turbidity, r[1].flags);
  }
  std::printf(
      "  sd over the morning: Preetham T %.4f; attenuation T %.4f (P), %.4f (HW); HW T %.4f\n",
      sd(t_p), sd(at_p), sd(at_h), sd(t_h));
  EXPECT_LE(sd(t_p), 0.05);
  EXPECT_LE(sd(at_p), 0.05);
  EXPECT_LE(sd(at_h), 0.05);
}

}  // namespace
