#include "core/estimate/sky_shape.hpp"

namespace aerial {

const PerezLinearY& perez_linear_y() {
  static const PerezLinearY c = [] {
    const PerezCoefficients c0 = perez_coefficients(PerezChannel::Y, 0.0);
    const PerezCoefficients c1 = perez_coefficients(PerezChannel::Y, 1.0);
    return PerezLinearY{c0, {c1.A - c0.A, c1.B - c0.B, c1.C - c0.C, c1.D - c0.D, c1.E - c0.E}};
  }();
  return c;
}

SkyShape::SkyShape(SkyModel model, double ground_albedo, double sun_zenith_rad) : model_(model) {
  if (model_ != SkyModel::HosekWilkie) return;
  const double eta = M_PI / 2 - sun_zenith_rad;
  for (int t = 0; t < kHosekTurbidities; ++t) {
    double q[kHosekParams + 1];
    hosek_channel_params(1, static_cast<double>(t + 1), ground_albedo, eta, q);
    for (int k = 0; k < kHosekParams; ++k) hosek_y_[t][k] = q[k];
  }
}

}  // namespace aerial
