// The integration grid over the visible band (Eq. 8, 17: 380–780 nm) and camera responses on it.
#pragma once

#include <array>
#include <vector>

#include "core/spectral/sensitivity.hpp"

namespace aerial {

constexpr double kVisibleMin_nm = 380.0;
constexpr double kVisibleMax_nm = 780.0;

struct SpectralGrid {
  std::vector<double> wavelength_nm;
  std::vector<double> trapezoid_weight_nm;  // ∫ f dλ ≈ Σ f_i w_i
};

// step must divide 400 nm (1, 2, 4, 5, 8, 10, 20, 25, 40, 50, 80, 100, 200, 400).
SpectralGrid make_grid(double step_nm);

// Piecewise-linear interpolation of tabulated data, 0 outside the table.
double interpolate_linear(const std::vector<double>& x, const std::vector<double>& y, double at);

// q_c resampled onto the grid and normalised: weight[c][i] = q_c(λ_i)·w_i / Σ_j q_c(λ_j)·w_j, so
// Γ_c(s) = Σ_i weight[c][i]·exp(−β(λ_i)·s) (Eq. 17).
struct CameraResponse {
  std::vector<double> wavelength_nm;
  std::array<std::vector<double>, 3> weight;
};

CameraResponse make_response(const CameraSensitivity& camera, const SpectralGrid& grid);

// Channel c of a camera's sensitivity divided by its largest value (so in [0, 1]; all 0 for a
// channel without a positive value). The normalisation makes q_c's scale irrelevant; dividing by
// the peak first keeps the sums finite for any finite table (1e308 and 1e300 give the same Γ).
std::vector<double> channel_scaled_to_max(const CameraSensitivity& camera, int c);

}  // namespace aerial
