// Attenuation textures: Γ_c on a texel grid that engines sample bilinearly (Eq. 16 in a shader).
//
// Texel mapping (one formula, reproduced by bindings/shaders aerial_lut_uv()):
//   column i ∈ [0, W−1]: s_i = s_max · (i/(W−1))³          (u = cbrt(s/s_max))
//   row j ∈ [0, H−1], v = j/(H−1):
//     distance-turbidity: T_j = T_min + ε·((1 + (T_max−T_min)/ε)^v − 1),  ε = kLutTurbidityEpsilon
//     distance-elevation: w(α_j) = w(α_min) + (w(α_max) − w(α_min))·v,  w(α) = sign
//     α·sqrt(|α|/(π/2))
// Why: Γ ≈ exp(−β s) has its largest curvature near s = 0; with u = cbrt(s/s_max) the linear-
// interpolation error |Γ''|h²/8 grows only like (β s_max)^(2/3) instead of β s_max (u = s) — 256
// columns keep it below 1/1024 up to β·s_max ≈ 3600. Along T, ∂²Γ/∂T² ∝ (∂β/∂T · s)²·Γ peaks where
// T is small; the logarithmic rows put ~T/ε-proportional spacing there. Along α, a long path's
// optical depth changes fastest just above the horizon (s·sin α ~ H_M = 1.2 km, i.e. α ~ 1° at
// 70 km); the square-root warp puts rows there. A test holds all three at 1/1024.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/atmosphere/atmosphere.hpp"
#include "core/common/constants.h"  // the numeric constants: their one definition
#include "core/spectral/grid.hpp"

namespace aerial {

enum class LutLayout { Distance = 0, DistanceTurbidity = 1, DistanceElevation = 2 };
enum class TexelFormat { Rgba32f = 0, Rgba16f = 1 };
// TopDown: buffer row (EXR scanline) r holds LUT row j = r; BottomUp: j = H−1−r (for loaders that
// put scanline 0 at the bottom, v = 1, such as three.js's EXRLoader).
enum class LutRowOrder { TopDown = 0, BottomUp = 1 };

constexpr double kLutTurbidityEpsilon = AERIAL_LUT_TURBIDITY_EPSILON;

struct LutDesc {
  LutLayout layout = LutLayout::Distance;
  int width = 256;
  int height = 64;
  TexelFormat format = TexelFormat::Rgba32f;
  double max_distance_m = 100000.0;
  double turbidity_min = 1.0;
  double turbidity_max = 20.0;
  double elevation_min_rad = 0.0;
  double elevation_max_rad = 1.5707963267948966;
  LutRowOrder row_order = LutRowOrder::TopDown;
};

void check_lut_desc(const LutDesc& d, const char* what = "desc");
int lut_rows(const LutDesc& d);           // 1 for Distance
double elevation_warp(double alpha_rad);  // w(α) above
double elevation_unwarp(double w);
std::uint64_t lut_size_bytes(const LutDesc& d);

double lut_column_distance_m(const LutDesc& d, double x);         // x ∈ [0, W−1]
double lut_distance_column(const LutDesc& d, double distance_m);  // inverse, clamped
double lut_row_parameter(const LutDesc& d, double y);             // y ∈ [0, H−1]
double lut_parameter_row(const LutDesc& d, double parameter);     // inverse, clamped
// LUT row (y above, v·(H−1)) ↔ buffer row / EXR scanline per row_order (its own inverse).
double lut_buffer_row(const LutDesc& d, double row);

// What texel (x, y) of the buffer holds (x ∈ [0, W−1], y ∈ [0, H−1] a buffer row, OutOfDomain
// naming x or y otherwise): {distance (m), row parameter (turbidity or elevation, rad)}.
std::array<double, 2> lut_texel_params(const LutDesc& d, double x, double y);
// Texture coordinates (u, v) ∈ [0, 1]² of (distance, row parameter) in the buffer, texel centres
// at ((i + 1/2)/W, (r + 1/2)/H) as a GPU samples them; both clamped to the LUT's range
// (InvalidArgument naming a value that is not finite).
std::array<double, 2> lut_texture_coordinates(const LutDesc& d, double distance_m,
                                              double row_parameter);

// Fills texels (lut_size_bytes bytes, row-major RGBA; LUT row j at buffer row lut_buffer_row(j)).
// Distance/DistanceElevation use atmosphere.turbidity; DistanceTurbidity ignores it.
void fill_lut(const CameraResponse& response, const Atmosphere& atmosphere, const LutDesc& d,
              void* texels);

// Bilinear sample of a filled float LUT at (distance, parameter), as a GPU sampler does.
std::array<double, 3> sample_lut(const LutDesc& d, const void* texels, double distance_m,
                                 double parameter);

// The descriptor's mapping and row order as text (the EXR header's "aerial.mapping" and
// "aerial.rowOrder", core/io/lut_exr.hpp; the CLI's --json prints the same values).
std::string lut_mapping_string(const LutDesc& d);
std::string lut_row_order_string(const LutDesc& d);

}  // namespace aerial
