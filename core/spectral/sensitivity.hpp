// Camera spectral sensitivities q_c(λ) (Eq. 8): built-in measured curves (compiled in from
// core/spectral/data, provenance there) and user data from arrays or CSV (wavelength_nm,r,g,b).
#pragma once

#include <array>
#include <string>
#include <vector>

namespace aerial {

struct CameraSensitivity {
  std::string name;
  std::string source;
  std::vector<double> wavelength_nm;       // strictly increasing
  std::vector<std::array<double, 3>> rgb;  // ≥ 0
};

// Built-in names: "srgb" (CIE 1931 CMFs → linear sRGB primaries, negative lobes clipped),
// "cie1931-xyz", "canon-eos-5d-mark-ii", "nikon-d5100", "sigma-sd-merrill".
const std::vector<CameraSensitivity>& builtin_cameras();
const CameraSensitivity& builtin_camera(const std::string& name);  // throws NotFound

// Validates (sizes, monotone λ within [300, 1000] nm, finite, ≥ 0, positive integral per channel).
CameraSensitivity make_sensitivity(std::string name, std::vector<double> wavelength_nm,
                                   std::vector<std::array<double, 3>> rgb);

// CSV text → sensitivity: '#' comment lines, header wavelength_nm,r,g,b (any case). `origin`
// names the file in messages. Throws Parse with the line number.
CameraSensitivity parse_sensitivity_csv(const std::string& text, const std::string& origin);
CameraSensitivity load_sensitivity_csv(const std::string& path);  // Io / Parse

// Generic numeric CSV used for the embedded tables: returns columns after the header.
std::vector<std::vector<double>> parse_numeric_csv(const std::string& text,
                                                   const std::string& origin,
                                                   std::size_t expected_columns,
                                                   std::vector<std::string>* header = nullptr);

}  // namespace aerial
