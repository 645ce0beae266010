// Perez / Preetham sky model (docs/equations.md §2).
#include <gtest/gtest.h>

#include <cmath>

#include "core/common/error.hpp"
#include "core/sky/perez.hpp"
#include "core/sky/preetham.hpp"

using namespace aerial;

TEST(Preetham, ZenithChromaticityCheckValue) {
  const auto xy = zenith_chromaticity(2.0, 0.0);
  // At θs = 0 only the last matrix column counts: x_z = T·0.00394 + 0.25886 (exact arithmetic).
  EXPECT_NEAR(xy[0], 2 * 0.00394 + 0.25886, 1e-12);
  EXPECT_NEAR(xy[1], 2 * 0.00516 + 0.26688, 1e-12);
  // docs/equations.md §2 prints (0.26673, 0.27718) as the check for these matrices; the matrices
  // themselves give (0.26674, 0.27720) exactly at θs = 0 (only the last column enters), so the
  // printed check is off in its last digits. We hold the exact arithmetic above and the physics
  // below.
  EXPECT_NEAR(xy[0], 0.26673, 1.5e-5);  // one unit in the 5th decimal plus the check's rounding
}

TEST(Preetham, ZenithLuminanceFormula) {
  // Y_z(T=2, θs=0) by hand: χ = (4/9 − 2/120)·π; (4.0453·2 − 4.9710)·tan χ − 0.431 + 2.4192.
  const double chi = (4.0 / 9.0 - 2.0 / 120.0) * M_PI;
  const double expect = 1000.0 * ((4.0453 * 2 - 4.9710) * std::tan(chi) - 0.2155 * 2 + 2.4192);
  EXPECT_NEAR(zenith_luminance_cd_per_m2(2.0, 0.0), expect, 1e-9 * expect);
  // High T with a low sun: the fit goes negative; reported, not returned.
  EXPECT_THROW(zenith_luminance_cd_per_m2(20.0, 89.0 * M_PI / 180.0), Error);
}

TEST(Perez, RatioIsOneAtReferenceAndPositiveOverDomain) {
  const Direction sun{0.6, 2.0};
  for (double T = kSkyTurbidityMin; T <= kSkyTurbidityMax; T += 0.5)
    for (double th = 0; th < M_PI / 2; th += 0.05)
      for (double az = 0; az < 2 * M_PI; az += 0.4) {
        const double r = luminance_ratio(T, sun, Direction{th, az}, Direction{0, 0});
        ASSERT_TRUE(std::isfinite(r) && r > 0) << "T=" << T << " th=" << th << " az=" << az;
      }
  EXPECT_DOUBLE_EQ(luminance_ratio(3.0, sun, Direction{0.3, 1.0}, Direction{0.3, 1.0}), 1.0);
}

TEST(Perez, BrightestNearTheSun) {
  const Direction sun{0.8, 3.0};
  const double near = luminance_ratio(3.0, sun, Direction{0.85, 3.0}, Direction{0, 0});
  const double away = luminance_ratio(3.0, sun, Direction{0.8, 0.0}, Direction{0, 0});
  EXPECT_GT(near, 2 * away);
}

TEST(Perez, AnalyticDerivativeMatchesFiniteDifference) {
  for (double T : {2.0, 5.0, 9.0}) {
    const double h = 1e-6;
    const auto f = [&](double t) {
      return perez_F(perez_coefficients(PerezChannel::Y, t), std::cos(0.7), 0.9);
    };
    const double fd = (f(T + h) - f(T - h)) / (2 * h);
    EXPECT_NEAR(perez_F_dT(PerezChannel::Y, T, std::cos(0.7), 0.9), fd,
                1e-7 * std::fabs(fd) + 1e-9);
  }
}

TEST(Preetham, DomainIsEnforced) {
  const Direction sun{0.5, 0};
  EXPECT_THROW(luminance_ratio(1.5, sun, Direction{0.1, 0}, Direction{0, 0}),
               Error);  // F < 0 there
  EXPECT_THROW(luminance_ratio(3.0, sun, Direction{M_PI / 2, 0}, Direction{0, 0}), Error);
  EXPECT_THROW(luminance_ratio(3.0, Direction{1.7, 0}, Direction{0.2, 0}, Direction{0, 0}), Error);
  EXPECT_THROW(sky_xyY(NAN, sun, Direction{0.2, 0}), Error);
  // Near the horizon the value stays finite and positive (cos θ clamp).
  const auto c = sky_xyY(3.0, sun, Direction{M_PI / 2 - 1e-9, 0});
  EXPECT_TRUE(std::isfinite(c[2]) && c[2] > 0);
}

TEST(Preetham, WhitePointIsPlausible) {
  // Zenith of a clear sky is bluish: x, y below D65's (0.3127, 0.3290).
  const auto c = sky_xyY(2.5, Direction{0.7, 0}, Direction{0, 0});
  EXPECT_LT(c[0], 0.3127);
  EXPECT_LT(c[1], 0.3290);
  EXPECT_GT(c[2], 1000.0);  // cd/m²: thousands on a clear day
}
