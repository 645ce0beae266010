// Attenuation Γ_c(s) (paper Eq. 17; docs/equations.md §4):
//   Γ_c(s) = ∫ exp(−β_sc(λ,T,h0)·s) q_c(λ) dλ / ∫ q_c(λ) dλ
// with the slant-path optical depth of core/atmosphere/optical_depth.hpp for elevation α ≠ 0.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/atmosphere/atmosphere.hpp"
#include "core/spectral/grid.hpp"

namespace aerial {

// β_R(λ_i, h0) and β_M(λ_i, T, h0) tabulated on a response's grid, for fast repeated Γ.
class AttenuationModel {
 public:
  AttenuationModel(const CameraResponse& response, const Atmosphere& atmosphere);

  // Γ_c for one distance (m, ≥ 0) along elevation α (rad). Double precision.
  std::array<double, 3> gamma(double distance_m, double elevation_rad = 0.0) const;

  // Smallest distance where 1 − Γ_c ≥ threshold in some channel (Γ is non-increasing in s, so
  // nearer pixels change by less than threshold). +inf if never reached within 1e9 m.
  double distance_where_haze_reaches(double threshold, double elevation_rad = 0.0) const;

  const CameraResponse& response() const { return response_; }
  const Atmosphere& atmosphere() const { return atmosphere_; }
  const std::vector<double>& beta_rayleigh_per_m_table() const { return beta_r_; }
  const std::vector<double>& beta_mie_per_m_table() const { return beta_m_; }

 private:
  CameraResponse response_;
  Atmosphere atmosphere_;
  std::vector<double> beta_r_, beta_m_;
};

// Reference path: 1 nm grid, double precision, independent of any context step.
constexpr double kReferenceStepNm = 1.0;
const SpectralGrid& reference_grid();  // 380–780 nm every kReferenceStepNm
std::array<double, 3> gamma_reference(const CameraSensitivity& camera, const Atmosphere& atmosphere,
                                      double distance_m, double elevation_rad = 0.0);

// Largest distance count of one gamma_at_distances call.
constexpr std::int64_t kMaxGammaDistances = std::int64_t{1} << 28;

// Γ_c(s_i) (Eq. 17) for count distances s_i (m) along elevation α (rad, [−π/2, π/2]):
// gamma_rgb[3i + c]. Validates everything before writing (naming the argument): elevation_rad
// (OutOfDomain), count in [0, kMaxGammaDistances], each distance_m[i] finite and ≥ 0, the arrays
// not NULL (InvalidArgument), the atmosphere (AttenuationModel).
void gamma_at_distances(const CameraResponse& response, const Atmosphere& atmosphere,
                        double elevation_rad, const double* distance_m, std::int64_t count,
                        double* gamma_rgb);
// The same on the reference path: camera's response on reference_grid().
void gamma_reference_at_distances(const CameraSensitivity& camera, const Atmosphere& atmosphere,
                                  double elevation_rad, const double* distance_m,
                                  std::int64_t count, double* gamma_rgb);

}  // namespace aerial
