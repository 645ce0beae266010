// A camera profile (docs/camera_profile.md): what a camera does to the light between the sky and
// the frame's values — its response (inverse, per channel), black and saturation levels,
// vignetting, geometry and exposure — read from a versioned JSON file. Estimation linearises the
// pixels it samples through it (linear_rgb), at the cost of a table look-up per channel.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/camera/projection.hpp"
#include "core/common/image_view.hpp"

namespace aerial {

// The version this library writes and the newest it reads ("aerial_camera_profile": N).
constexpr int kCameraProfileVersion = 1;
// Samples per channel of a tabulated inverse response: [2, kCameraProfileMaxTable].
constexpr int kCameraProfileMaxTable = 65536;

enum class ResponseKind { Linear = 0, Srgb = 1, Gamma = 2, Table = 3 };

struct CameraProfile {
  int version = kCameraProfileVersion;
  std::string name;         // free text ("" when absent)
  std::string sensitivity;  // built-in camera sensitivity name ("" when absent)
  bool has_response = false;
  ResponseKind response_kind = ResponseKind::Linear;
  double response_exponent = 1;                 // Gamma: linear = u^exponent
  std::array<std::vector<double>, 3> response;  // Table: inverse response per channel, N each
  double black_level = 0;                       // normalised code value of no light
  double saturation_level = 1;  // normalised code value at and above which a channel is clipped
  bool has_saturation_level = false;
  bool has_vignetting = false;
  std::array<double, 2> vignetting_center_px{0, 0};
  double vignetting_radius_px = 1;
  std::array<double, 3> vignetting_coefficients{0, 0, 0};  // a2, a4, a6
  bool has_geometry = false;
  Projection geometry;
  bool has_exposure = false;
  double exposure_time_s = NAN, exposure_iso = NAN, exposure_f_number = NAN;

  // Filled by finish_camera_profile: the linear value of each 8-bit code per channel (black level,
  // inverse response), so that an 8-bit pixel costs one look-up per channel.
  std::array<std::array<double, 256>, 3> code_to_linear{};
};

// Validates every field (Parse naming the key and origin) and fills code_to_linear.
void finish_camera_profile(CameraProfile* profile, const std::string& origin);

// From JSON text (origin names it in messages) or a file (a regular file, size and nesting bounded:
// core/common/json.hpp).
CameraProfile parse_camera_profile(const std::string& json_text, const std::string& origin);
CameraProfile load_camera_profile(const std::string& path);

// Relative linear radiance of normalised code value v in channel c (black level removed, inverse
// response applied; no vignetting, no clipping test).
double profile_linear(const CameraProfile& p, int channel, double v);

// The vignetting gain 1 + a2ρ² + a4ρ⁴ + a6ρ⁶ at pixel centre (x + 0.5, y + 0.5) (1 without
// vignetting).
inline double vignetting_gain(const CameraProfile& p, int x, int y) {
  if (!p.has_vignetting) return 1.0;
  const double dx = x + 0.5 - p.vignetting_center_px[0], dy = y + 0.5 - p.vignetting_center_px[1];
  const double rho2 = (dx * dx + dy * dy) / (p.vignetting_radius_px * p.vignetting_radius_px);
  const auto& a = p.vignetting_coefficients;
  return 1.0 + rho2 * (a[0] + rho2 * (a[1] + rho2 * a[2]));
}

// Linear RGB of pixel (x, y) through the profile: black level, inverse response, divided by the
// vignetting gain. False when a channel is clipped (its value ≥ saturation_level) or the gain is
// not positive. step_rgb (may be null) gets each channel's linear quantisation step there (8-bit:
// the code step through the table; float: 0).
bool profile_linear_rgb(const CameraProfile& p, const ImageView& frame, int x, int y,
                        std::array<double, 3>* rgb, std::array<double, 3>* step_rgb);

}  // namespace aerial
