// Hosek & Wilkie (2012) analytic sky-dome radiance, CIE XYZ channels (docs/equations.md §6; "An
// Analytic Model for Full Spectral Sky-Dome Radiance", ACM TOG 31(4), Eq. 9 and Sect. 5–6). Written
// from the paper and docs/equations.md §6; the coefficient tables (core/sky/data, BSD-3) are the
// authors' numbers.
//
// Per channel C ∈ {X, Y, Z}: L_C(θ, γ) = F_C(θ, γ)·L_M,C with
//   F(θ, γ) = (1 + A·exp(B / (cos θ + 0.01))) · (C + D·exp(E·γ) + F·cos²γ + G·χ(H, γ) + I·√cos θ)
//   χ(g, α) = (1 + cos²α) / (1 + g² − 2g·cos α)^{3/2}
// θ view zenith, γ angle between view and sun, η solar elevation. Each of A…I and L_M is a quintic
// Bézier (weights 1, 5, 10, 10, 5, 1) over 6 control points in x = (η / (π/2))^{1/3}, interpolated
// linearly in turbidity between ⌊T⌋ and ⌊T⌋ + 1 and linearly in ground albedo between the albedo-0
// and albedo-1 tables. Stored parameter order is A B C D E F G I H; here it is A…I.
// Y·683 is luminance in cd/m² (the authors' changelog); the absolute scale against measured skies
// is uncertain, so estimation uses shapes with a fitted scale.
//
// Domain: T ∈ [kHosekTurbidityMin, kHosekTurbidityMax], albedo ∈ [0, 1], sun elevation ∈ [0, π/2],
// views at or above the horizon (cos θ ≥ 0).
#pragma once

#include <array>
#include <cmath>

#include "core/common/direction.hpp"
#include "core/sky/sky_model.hpp"

namespace aerial {

constexpr int kHosekParams = 9;  // A…I
constexpr int kHosekControlPoints = 6;
constexpr int kHosekTurbidities = 10;
constexpr double kHosekLuminousEfficacy = 683.0;  // Y → cd/m²

// The authors' tables, parsed once from the compiled-in CSV, parameters in the order A…I.
struct HosekTables {
  double sky[3][2][kHosekTurbidities][kHosekControlPoints][kHosekParams];
  double radiance[3][2][kHosekTurbidities][kHosekControlPoints];
};
const HosekTables& hosek_tables();

// Throws OutOfDomain (InvalidArgument when not finite) naming the argument.
void check_hosek_domain(double turbidity, double ground_albedo, double sun_elevation_rad);

namespace hosek_detail {
inline double scalar_of(double v) { return v; }
template <typename J>
double scalar_of(const J& j) {
  return j.a;  // ceres::Jet
}
}  // namespace hosek_detail

// Parameters A…I (p[0..8]) and L_M (p[9]) of one channel (0 = X, 1 = Y, 2 = Z) at (T, albedo, η).
// Templated so that T and η can carry derivatives (ceres::Jet); no domain checks (the caller
// checked once): T is clamped to the table range, η to [0, π/2].
template <typename S>
void hosek_channel_params(int channel, const S& turbidity, double albedo,
                          const S& sun_elevation_rad, S out[kHosekParams + 1]) {
  using std::cbrt;
  const HosekTables& t = hosek_tables();
  S T = turbidity;
  if (hosek_detail::scalar_of(T) < kHosekTurbidityMin) T = S(kHosekTurbidityMin);
  if (hosek_detail::scalar_of(T) > kHosekTurbidityMax) T = S(kHosekTurbidityMax);
  int lo = static_cast<int>(std::floor(hosek_detail::scalar_of(T)));
  if (lo > static_cast<int>(kHosekTurbidityMax) - 1) lo = static_cast<int>(kHosekTurbidityMax) - 1;
  const S wt = T - S(lo);  // weight of table lo + 1; 1 at T = 10 (one table)
  S eta = sun_elevation_rad;
  if (hosek_detail::scalar_of(eta) > M_PI / 2) eta = S(M_PI / 2);
  // x = 0 for a sun on (or below) the horizon, as a constant: cbrt'(0) is infinite, and clamping η
  // to a tiny positive value instead would move x to cbrt(η) ≫ η (1e-9 rad gives x = 8.6e-4).
  const S x = hosek_detail::scalar_of(eta) > 0 ? S(cbrt(eta / (M_PI / 2))) : S(0.0);
  const S u = S(1.0) - x;
  // Bernstein basis of degree 5.
  const S b[kHosekControlPoints] = {u * u * u * u * u,           S(5.0) * x * u * u * u * u,
                                    S(10.0) * x * x * u * u * u, S(10.0) * x * x * x * u * u,
                                    S(5.0) * x * x * x * x * u,  x * x * x * x * x};
  const int ti[2] = {lo - 1, lo};  // table index of T = lo and lo + 1
  const S tw[2] = {S(1.0) - wt, wt};
  const double aw[2] = {1.0 - albedo, albedo};
  for (int p = 0; p <= kHosekParams; ++p) out[p] = S(0.0);
  for (int a = 0; a < 2; ++a) {
    if (aw[a] == 0.0) continue;
    for (int k = 0; k < 2; ++k) {
      const S w = tw[k] * aw[a];
      for (int c = 0; c < kHosekControlPoints; ++c) {
        const S wb = w * b[c];
        const double* q = t.sky[channel][a][ti[k]][c];
        for (int p = 0; p < kHosekParams; ++p) out[p] += wb * q[p];
        out[kHosekParams] += wb * t.radiance[channel][a][ti[k]][c];
      }
    }
  }
}

// F(θ, γ) of one channel from its parameters (A…I), cos θ ≥ 0, γ and cos γ.
template <typename S>
S hosek_F(const S* p, const S& cos_theta, const S& gamma, const S& cos_gamma) {
  using std::exp, std::sqrt;
  const S& A = p[0];
  const S& B = p[1];
  const S& C = p[2];
  const S& D = p[3];
  const S& E = p[4];
  const S& F = p[5];
  const S& G = p[6];
  const S& H = p[7];
  const S& I = p[8];
  const S u = S(1.0) + H * H - S(2.0) * H * cos_gamma;  // u^{3/2} as u·√u: no pow
  const S chi = (S(1.0) + cos_gamma * cos_gamma) / (u * sqrt(u));
  return (S(1.0) + A * exp(B / (cos_theta + S(0.01)))) *
         (C + D * exp(E * gamma) + F * cos_gamma * cos_gamma + G * chi + I * sqrt(cos_theta));
}

// F·L_M for X, Y, Z at (θ, γ) for a sun elevation η, taken as plain numbers (no geometric
// consistency between θ, γ and η is required; docs/equations.md §6's check values are given this
// way). Checked: the domain above, θ ∈ [0, π/2], γ ∈ [0, π].
std::array<double, 3> hosek_wilkie_xyz(double turbidity, double ground_albedo,
                                       double sun_elevation_rad, double view_zenith_rad,
                                       double gamma_rad);

// Sky radiance XYZ (F·L_M; ×683 for cd/m² in Y) in a view direction for a sun. Checked.
std::array<double, 3> hosek_wilkie_sky_xyz(double turbidity, double ground_albedo,
                                           const Direction& sun, const Direction& view);

}  // namespace aerial
