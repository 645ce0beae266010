#include "core/sky/perez.hpp"

#include <algorithm>
#include <cmath>

namespace aerial {
namespace {

// Rows A..E, columns (slope in T, intercept). Preetham et al. 1999, appendix A.2 (4 digits).
constexpr double kY[5][2] = {
    {0.1787, -1.4630}, {-0.3554, 0.4275}, {-0.0227, 5.3251}, {0.1206, -2.5771}, {-0.0670, 0.3703}};
constexpr double kx[5][2] = {{-0.0193, -0.2592},
                             {-0.0665, 0.0008},
                             {-0.0004, 0.2125},
                             {-0.0641, -0.8989},
                             {-0.0033, 0.0452}};
constexpr double ky[5][2] = {{-0.0167, -0.2608},
                             {-0.0950, 0.0092},
                             {-0.0079, 0.2102},
                             {-0.0441, -1.6537},
                             {-0.0109, 0.0529}};

const double (*table(PerezChannel c))[2] {
  switch (c) {
    case PerezChannel::Y:
      return kY;
    case PerezChannel::x:
      return kx;
    case PerezChannel::y:
      return ky;
  }
  return kY;
}

}  // namespace

PerezCoefficients perez_coefficients(PerezChannel channel, double T) {
  const auto* t = table(channel);
  return {t[0][0] * T + t[0][1], t[1][0] * T + t[1][1], t[2][0] * T + t[2][1],
          t[3][0] * T + t[3][1], t[4][0] * T + t[4][1]};
}

double perez_F(const PerezCoefficients& k, double cos_theta, double gamma) {
  const double c = std::max(cos_theta, kMinCosZenith);
  const double cg = std::cos(gamma);
  return (1.0 + k.A * std::exp(k.B / c)) * (1.0 + k.C * std::exp(k.D * gamma) + k.E * cg * cg);
}

double perez_F_dT(PerezChannel channel, double T, double cos_theta, double gamma) {
  const auto* t = table(channel);
  const PerezCoefficients k = perez_coefficients(channel, T);
  const double c = std::max(cos_theta, kMinCosZenith);
  const double cg = std::cos(gamma);
  const double eb = std::exp(k.B / c);
  const double ed = std::exp(k.D * gamma);
  const double f1 = 1.0 + k.A * eb;
  const double f2 = 1.0 + k.C * ed + k.E * cg * cg;
  // d/dT of each coefficient is its slope column.
  const double df1 = t[0][0] * eb + k.A * eb * t[1][0] / c;
  const double df2 = t[2][0] * ed + k.C * ed * gamma * t[3][0] + t[4][0] * cg * cg;
  return df1 * f2 + f1 * df2;
}

}  // namespace aerial
