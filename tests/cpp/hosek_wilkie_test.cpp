// Hosek–Wilkie 2012 forward model: docs/equations.md §6's check values (our numpy implementation,
// printed to 6 significant digits), the interpolation structure and the domain.
#include "core/sky/hosek_wilkie.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/error.hpp"

namespace aerial {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(HosekWilkie, SpecCheckValues) {
  struct Row {
    double theta, gamma, eta, T, albedo, X, Y, Z;
  };
  const Row rows[] = {
      {0, 0, 55, 2, 0.0, 7.38645, 7.71088, 11.8429},
      {60, 40, 35, 3, 0.3, 8.98297, 9.58196, 16.0395},
      {80, 120, 55, 6.5, 0.5, 17.1421, 18.321, 29.5004},
      {30, 10, 10, 9.2, 1.0, 21.0889, 21.4061, 15.3827},
      {45, 90, 80, 1.0, 0.2, 4.6439, 4.74702, 10.2883},
  };
  for (const Row& r : rows) {
    const auto xyz = hosek_wilkie_xyz(r.T, r.albedo, r.eta * kDeg, r.theta * kDeg, r.gamma * kDeg);
    const double want[3] = {r.X, r.Y, r.Z};
    for (int c = 0; c < 3; ++c) {
      // Six printed significant digits: half a unit in the 6th digit, relative ≤ 5e-6 (5e-5 for
      // the value printed with 5 digits, 4.6439).
      const double tol = (c == 0 && r.X == 4.6439 ? 5e-5 : 5e-6) * want[c] + 1e-12;
      EXPECT_NEAR(xyz[c], want[c], tol) << "row T=" << r.T << " channel " << c;
    }
  }
}

TEST(HosekWilkie, InterpolatesLinearlyInTurbidityAndAlbedo) {
  const double eta = 40 * kDeg, th = 50 * kDeg, g = 70 * kDeg;
  for (int c = 0; c < 3; ++c) {
    // F·L_M is not linear in T (a product of parameter-linear factors): the parameters are.
    double p3[10], p4[10], pm[10];
    hosek_channel_params(c, 3.0, 0.4, eta, p3);
    hosek_channel_params(c, 4.0, 0.4, eta, p4);
    hosek_channel_params(c, 3.25, 0.4, eta, pm);
    for (int k = 0; k < 10; ++k)
      EXPECT_NEAR(pm[k], 0.75 * p3[k] + 0.25 * p4[k], 1e-12 * (1 + std::fabs(pm[k])));
    double q0[10], q1[10], qm[10];
    hosek_channel_params(c, 5.0, 0.0, eta, q0);
    hosek_channel_params(c, 5.0, 1.0, eta, q1);
    hosek_channel_params(c, 5.0, 0.3, eta, qm);
    for (int k = 0; k < 10; ++k)
      EXPECT_NEAR(qm[k], 0.7 * q0[k] + 0.3 * q1[k], 1e-12 * (1 + std::fabs(qm[k])));
  }
  // T = 10 uses the last table alone: continuous from below.
  const double below = hosek_wilkie_xyz(10.0 - 1e-9, 0.2, eta, th, g)[1];
  EXPECT_NEAR(hosek_wilkie_xyz(10.0, 0.2, eta, th, g)[1], below, 1e-6 * below);
}

TEST(HosekWilkie, DomainIsChecked) {
  EXPECT_THROW(hosek_wilkie_xyz(0.99, 0.2, 0.5, 0.5, 0.5), Error);
  EXPECT_THROW(hosek_wilkie_xyz(10.01, 0.2, 0.5, 0.5, 0.5), Error);
  EXPECT_THROW(hosek_wilkie_xyz(3, -0.1, 0.5, 0.5, 0.5), Error);
  EXPECT_THROW(hosek_wilkie_xyz(3, 1.1, 0.5, 0.5, 0.5), Error);
  EXPECT_THROW(hosek_wilkie_xyz(3, 0.2, -0.01, 0.5, 0.5), Error);
  EXPECT_THROW(hosek_wilkie_xyz(3, 0.2, M_PI / 2 + 0.01, 0.5, 0.5), Error);
  EXPECT_THROW(hosek_wilkie_xyz(3, 0.2, 0.5, M_PI / 2 + 0.01, 0.5), Error);
  EXPECT_THROW(hosek_wilkie_xyz(NAN, 0.2, 0.5, 0.5, 0.5), Error);
  try {
    hosek_wilkie_xyz(3, 2.0, 0.5, 0.5, 0.5);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::OutOfDomain);
    EXPECT_NE(std::string(e.what()).find("ground_albedo"), std::string::npos);
  }
  // Edges of the domain are finite and positive: sun on the horizon and at the zenith, view on
  // the horizon, T = 1 and 10, albedo 0 and 1.
  for (double T : {1.0, 10.0})
    for (double a : {0.0, 1.0})
      for (double eta : {0.0, M_PI / 2})
        for (double th : {0.0, M_PI / 2}) {
          const auto v = hosek_wilkie_xyz(T, a, eta, th, 0.3);
          for (double x : v) EXPECT_TRUE(std::isfinite(x) && x > 0) << T << " " << a << " " << eta;
        }
}

}  // namespace
}  // namespace aerial
