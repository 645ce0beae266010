// Rayleigh and Mie scattering coefficients (paper Sect. 2.1, 4; Eq. 3, 4, 10–14; docs/equations.md
// §1). λ in metres inside the formulas; β in m⁻¹.
#pragma once

#include "core/atmosphere/atmosphere.hpp"

namespace aerial {

// Constants (docs/equations.md §1). Exact = defined by the model; fitted = chosen by the paper's
// authors.
constexpr double kAirRefractiveIndex = 1.0003;         // n, visible band (Preetham 1999)
constexpr double kMolecularDensity_per_m3 = 2.545e25;  // N, standard atmosphere
constexpr double kDepolarization = 0.035;              // p_n, air
constexpr double kRayleighScaleHeight_m = 7994.0;      // H_R
constexpr double kMieScaleHeight_m = 1200.0;           // H_M
constexpr double kJungeExponent = 4.0;                 // ν
// K_R = 0.0141 / 0.013563 (fitted: matches β_R(550 nm) to McCartney's 0.0141 km⁻¹; Eq. 11)
constexpr double kRayleighCorrection = 0.0141 / 0.013563;
// K_M = 0.0092 (fitted, wavelength independent: β_M(550, T = 1.6) = 0.0639 km⁻¹; Eq. 13)
constexpr double kMieFudgeMorales = 0.0092;
constexpr double kReferenceWavelength_nm = 550.0;

// β_R(λ, h) (Eq. 3 × K_R for Morales2014 only, Eq. 10–11).
double beta_rayleigh_per_m(double wavelength_nm, double height_m, ScatteringModel model);

// Mie concentration factor c(T) in m⁻² · (the Junge factor's units): docs/equations.md §1.
double mie_concentration(double turbidity, ScatteringModel model);

// Wavelength-dependent fudge K(λ): Preetham's table for zhao/preetham1999, K_M for morales2014.
double mie_fudge(double wavelength_nm, ScatteringModel model);

// β_M(λ, T, h) (Eq. 4 / Eq. 12–14).
double beta_mie_per_m(double wavelength_nm, double turbidity, double height_m,
                      ScatteringModel model);

// ∂β_M/∂T (β_M is affine in T in every model).
double beta_mie_per_m_per_turbidity(double wavelength_nm, double height_m, ScatteringModel model);

}  // namespace aerial
