// Luminance shape F(θ, γ; T) of a sky model, the part of the model that turbidity estimation fits
// (the absolute scale — Preetham's Y_z/F(0, θ_s), Hosek–Wilkie's L_M — is the fit's free scale k).
//
//   Preetham (docs/equations.md §2, Eq. 6): F = (1 + A·e^{B/cos θ})(1 + C·e^{Dγ} + E·cos²γ), A…E
//   linear in T. Hosek–Wilkie (docs/equations.md §6), Y channel: F = (1 + A·e^{B/(cos θ+0.01)})(C +
//   D·e^{Eγ} + F·cos²γ +
//     G·χ(H, γ) + I·√cos θ), A…I piecewise linear in T between the integer tables for a fixed sun.
//
// Templated on the scalar so that ceres::Jet carries derivatives in T (and in the sun's direction
// for sun refinement). log F is what the fit uses: F is clamped to ≥ kMinShape so that a model
// evaluated at a domain edge gives a large residual rather than −inf or NaN.
#pragma once

#include <array>
#include <cmath>

#include "core/sky/hosek_wilkie.hpp"
#include "core/sky/perez.hpp"
#include "core/sky/sky_model.hpp"

namespace aerial {

constexpr double kMinShape = 1e-12;

// Perez Y coefficients as intercept + slope·T (Preetham 1999: linear in T).
struct PerezLinearY {
  PerezCoefficients intercept, slope;
};
const PerezLinearY& perez_linear_y();

// Preetham's Y coefficients at T, and F(θ, γ) from them (Eq. 6): the one definition the fits use
// (log_F below, the sun-refinement residuals). G is the scalar of γ and cos γ (double, or a Jet
// when the sun carries derivatives).
template <typename S>
struct PerezY {
  S A, B, C, D, E;
};
template <typename S>
PerezY<S> perez_y_at(const S& T) {
  const PerezLinearY& L = perez_linear_y();
  return {L.intercept.A + L.slope.A * T, L.intercept.B + L.slope.B * T,
          L.intercept.C + L.slope.C * T, L.intercept.D + L.slope.D * T,
          L.intercept.E + L.slope.E * T};
}
template <typename S, typename G>
S perez_y_F(const PerezY<S>& k, double c, const G& gamma, const G& cos_gamma) {
  using std::exp;
  return (S(1.0) + k.A * exp(k.B / c)) *
         (S(1.0) + k.C * exp(k.D * gamma) + k.E * cos_gamma * cos_gamma);
}

// log of a shape value, clamped to ≥ kMinShape (a model at a domain edge gives a large residual,
// not −inf or NaN; the clamped value carries no derivative).
template <typename S>
S log_shape(S F) {
  using std::log;
  if (!(hosek_detail::scalar_of(F) > kMinShape)) F = S(kMinShape) + F * 0.0;
  return log(F);
}

// Shape of one model for one sun. For Hosek–Wilkie the Y-channel parameters of the ten turbidity
// tables are evaluated at the sun's elevation and the albedo once, here.
class SkyShape {
 public:
  SkyShape(SkyModel model, double ground_albedo, double sun_zenith_rad);

  SkyModel model() const { return model_; }

  // cos θ as the model uses it: Preetham clamps to kMinCosZenith (perez.hpp), Hosek–Wilkie to ≥ 0.
  double view_cos(double cos_theta) const {
    return model_ == SkyModel::Preetham ? std::max(cos_theta, kMinCosZenith)
                                        : std::max(cos_theta, 0.0);
  }

  // log F at turbidity T (clamped to the model's table range by the caller) for a view with
  // c = view_cos(cos θ), angle γ to the sun and cos γ.
  template <typename S>
  S log_F(const S& T, double c, double gamma, double cos_gamma) const {
    if (model_ == SkyModel::Preetham)
      return log_shape(perez_y_F(perez_y_at(T), c, gamma, cos_gamma));
    S p[kHosekParams];
    hosek_params_at(T, p);
    return log_shape(hosek_F(p, S(c), S(gamma), S(cos_gamma)));
  }

  // log F for many views at one T: the model's coefficients once, then each view. c, gamma and
  // cos_gamma as for log_F; out[i] for i < n.
  template <typename S>
  void log_F_many(const S& T, int n, const double* c, const double* gamma, const double* cos_gamma,
                  S* out) const {
    if (model_ == SkyModel::Preetham) {
      const PerezY<S> k = perez_y_at(T);
      for (int i = 0; i < n; ++i) out[i] = log_shape(perez_y_F(k, c[i], gamma[i], cos_gamma[i]));
      return;
    }
    S p[kHosekParams];
    hosek_params_at(T, p);
    for (int i = 0; i < n; ++i)
      out[i] = log_shape(hosek_F(p, S(c[i]), S(gamma[i]), S(cos_gamma[i])));
  }

  // Hosek–Wilkie Y parameters at T from the per-sun tables (linear between integer tables).
  template <typename S>
  void hosek_params_at(const S& turbidity, S p[kHosekParams]) const {
    S T = turbidity;
    if (hosek_detail::scalar_of(T) < kHosekTurbidityMin) T = S(kHosekTurbidityMin);
    if (hosek_detail::scalar_of(T) > kHosekTurbidityMax) T = S(kHosekTurbidityMax);
    int lo = static_cast<int>(std::floor(hosek_detail::scalar_of(T)));
    if (lo > kHosekTurbidities - 1) lo = kHosekTurbidities - 1;
    const S w = T - S(lo);
    for (int k = 0; k < kHosekParams; ++k)
      p[k] = hosek_y_[lo - 1][k] + w * (hosek_y_[lo][k] - hosek_y_[lo - 1][k]);
  }

 private:
  SkyModel model_;
  std::array<std::array<double, kHosekParams>, kHosekTurbidities> hosek_y_{};
};

// log F of the model with the sun as a variable (sun refinement): θ_s carries derivatives, so the
// Hosek–Wilkie parameters are evaluated at η = π/2 − θ_s per call.
template <typename S>
void hosek_y_params(const S& T, double albedo, const S& sun_zenith, S p[kHosekParams]) {
  S q[kHosekParams + 1];
  hosek_channel_params(1, T, albedo, S(M_PI / 2) - sun_zenith, q);
  for (int k = 0; k < kHosekParams; ++k) p[k] = q[k];
}

}  // namespace aerial
