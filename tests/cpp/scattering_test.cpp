// docs/equations.md §1 check values for Rayleigh/Mie scattering, visibility and weather classes.
#include "core/atmosphere/scattering.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/atmosphere/optical_depth.hpp"
#include "core/atmosphere/visibility.hpp"
#include "core/common/error.hpp"

using namespace aerial;

namespace {
constexpr double kPerKm = 1000.0;
// SPEC values are printed to 3–4 significant digits: half a unit in the last digit.
constexpr double kPrintedRounding_per_km = 0.5e-5;
}  // namespace

TEST(Rayleigh, Uncorrected550nmIsTextbookValue) {
  // Zhao/Preetham use Eq. 3 without K_R: 0.01356 km⁻¹ (docs/equations.md §1 check).
  EXPECT_NEAR(beta_rayleigh_per_m(550, 0, ScatteringModel::Zhao) * kPerKm, 0.01356,
              kPrintedRounding_per_km);
  EXPECT_NEAR(beta_rayleigh_per_m(550, 0, ScatteringModel::Preetham1999) * kPerKm, 0.01356,
              kPrintedRounding_per_km);
}

TEST(Rayleigh, CorrectedMatchesMcCartney) {
  // K_R scales to McCartney's 0.0141 km⁻¹ — exact by construction of K_R = 0.0141/0.013563,
  // up to the 0.013563 being itself rounded (≤ 5e-7 relative).
  EXPECT_NEAR(beta_rayleigh_per_m(550, 0, ScatteringModel::Morales2014) * kPerKm, 0.0141, 1e-6);
}

TEST(Rayleigh, LambdaToTheMinusFourAndScaleHeight) {
  const double b450 = beta_rayleigh_per_m(450, 0, ScatteringModel::Morales2014);
  const double b900 = beta_rayleigh_per_m(900, 0, ScatteringModel::Morales2014);
  EXPECT_NEAR(b450 / b900, 16.0, 1e-12);
  const double h = 7994.0;  // one scale height: factor e
  EXPECT_NEAR(beta_rayleigh_per_m(550, 0, ScatteringModel::Morales2014) /
                  beta_rayleigh_per_m(550, h, ScatteringModel::Morales2014),
              std::exp(1.0), 1e-12);
}

TEST(Mie, ExceptionallyClearAtT16) {
  // K_M = 0.0092 is printed to 2 significant digits (±0.00005, i.e. ±0.54 % of β_M) and was fitted
  // so that β_M(550, 1.6) reproduces McCartney's 0.0639 km⁻¹: agreement is bounded by that
  // rounding.
  constexpr double kFudgeRounding = 0.00005 / 0.0092;
  EXPECT_NEAR(beta_mie_per_m(550, 1.6, 0, ScatteringModel::Morales2014) * kPerKm, 0.0639,
              0.0639 * kFudgeRounding);
}

TEST(Mie, ZeroAtTurbidityOneExactly) {
  EXPECT_EQ(beta_mie_per_m(550, 1.0, 0, ScatteringModel::Morales2014), 0.0);
  EXPECT_EQ(beta_mie_per_m(400, 1.0, 1234, ScatteringModel::Morales2014), 0.0);
}

TEST(Mie, LinearInTurbidity) {
  // SPEC: β_M(550, T, 0) ≈ 0.1064·(T − 1) km⁻¹ (0.1064 printed to 4 digits).
  for (double T : {1.3, 2.0, 4.36, 9.0, 20.0})
    EXPECT_NEAR(beta_mie_per_m(550, T, 0, ScatteringModel::Morales2014) * kPerKm, 0.1064 * (T - 1),
                0.00005 * (T - 1) + 1e-12)
        << "T = " << T;
}

TEST(Mie, BaselinesDifferByOneHundred) {
  // preetham1999 as printed (e-16) is exactly 100× zhao (e-18).
  for (double wl : {400.0, 550.0, 700.0})
    EXPECT_NEAR(beta_mie_per_m(wl, 3.0, 0, ScatteringModel::Preetham1999) /
                    beta_mie_per_m(wl, 3.0, 0, ScatteringModel::Zhao),
                100.0, 1e-9);
  EXPECT_NEAR(mie_fudge(550, ScatteringModel::Zhao), 0.6777, 5e-5);
  EXPECT_NEAR(mie_fudge(380, ScatteringModel::Zhao), 0.6504, 5e-5);
  EXPECT_NEAR(mie_fudge(780, ScatteringModel::Zhao), 0.6894, 5e-5);
}

TEST(OpticalDepth, SlantedTendsToHorizontal) {
  const double s = 30000.0;
  EXPECT_DOUBLE_EQ(effective_path_m(s, 0.0, 1200.0), s);
  // s_eff = s·(1 − x/2 + x²/6 …), x = s·sin α / H: first-order term checked, second-order bound.
  for (double sa : {1e-9, 1e-6, 1e-4}) {
    const double x = s * sa / 1200.0;
    EXPECT_NEAR(effective_path_m(s, sa, 1200.0), s * (1 - x / 2), s * x * x / 6 + 1e-9) << sa;
  }
  // Straight up over a long path: H (whole column above the observer).
  EXPECT_NEAR(effective_path_m(1e7, 1.0, 1200.0), 1200.0, 1e-9);
  // Looking down: denser air, longer effective path than s.
  EXPECT_GT(effective_path_m(s, -0.1, 1200.0), s);
  EXPECT_TRUE(std::isfinite(effective_path_m(1e8, -1.0, 1200.0)));
}

TEST(Visibility, RoundTripAndKoschmieder) {
  for (auto m :
       {ScatteringModel::Morales2014, ScatteringModel::Zhao, ScatteringModel::Preetham1999})
    for (double T : {1.0, 1.6, 2.5, 7.0, 19.0}) {
      Atmosphere a{T, 250.0, m};
      const double v = visibility_m(a);
      const double beta = beta_rayleigh_per_m(550, 250, m) + beta_mie_per_m(550, T, 250, m);
      EXPECT_NEAR(v, 3.912 / beta, 1e-9 * v);
      EXPECT_NEAR(turbidity_from_visibility(a, v), T, 1e-9 * T);
    }
  Atmosphere a{2.0, 0.0, ScatteringModel::Morales2014};
  EXPECT_THROW(turbidity_from_visibility(a, 1e7), Error);  // clearer than pure Rayleigh
  EXPECT_THROW(turbidity_from_visibility(a, -5), Error);
  EXPECT_THROW(turbidity_from_visibility(a, NAN), Error);
}

TEST(Weather, McCartneyClasses) {
  auto cls = [](double T) {
    return weather_class(Atmosphere{T, 0.0, ScatteringModel::Morales2014});
  };
  EXPECT_EQ(cls(1.6), WeatherClass::ExceptionallyClear);
  EXPECT_EQ(cls(2.0), WeatherClass::VeryClear);  // 0.106
  EXPECT_EQ(cls(3.5), WeatherClass::Clear);      // 0.266
  EXPECT_EQ(cls(6.0), WeatherClass::LightHaze);  // 0.532
  EXPECT_EQ(cls(12.0), WeatherClass::Haze);      // 1.17
  EXPECT_EQ(cls(25.0), WeatherClass::Fog);       // 2.55
}

TEST(Atmosphere, RejectsBadInputWithNames) {
  auto msg = [](Atmosphere a) {
    try {
      check_atmosphere(a);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(msg({0.5, 0, ScatteringModel::Morales2014}).find("turbidity"), std::string::npos);
  EXPECT_NE(msg({NAN, 0, ScatteringModel::Morales2014}).find("turbidity"), std::string::npos);
  EXPECT_NE(msg({2, INFINITY, ScatteringModel::Morales2014}).find("observer_height_m"),
            std::string::npos);
  EXPECT_NE(msg({2, 0, static_cast<ScatteringModel>(7)}).find("model"), std::string::npos);
  EXPECT_EQ(msg({2, 0, ScatteringModel::Zhao}), "");
}
