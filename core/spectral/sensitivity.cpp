#include "core/spectral/sensitivity.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "core/common/bounded_file.hpp"
#include "core/common/error.hpp"
#include "core/common/srgb.hpp"
#include "core/spectral/embedded.hpp"
#include "core/spectral/grid.hpp"

namespace aerial {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

CameraSensitivity from_table(const char* text, const char* name, const char* source) {
  auto cols = parse_numeric_csv(text, name, 4);
  std::vector<std::array<double, 3>> rgb(cols[0].size());
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = {cols[1][i], cols[2][i], cols[3][i]};
  CameraSensitivity s = make_sensitivity(name, cols[0], rgb);
  s.source = source;
  return s;
}

std::vector<CameraSensitivity> make_builtins() {
  std::vector<CameraSensitivity> out;
  const CameraSensitivity xyz =
      from_table(embedded::cie1931_2deg_cmf_380_780_1nm, "cie1931-xyz",
                 "CIE 1931 2-degree standard observer x̄ȳz̄, 380-780 nm 1 nm (CIE 015), via "
                 "colour-science 0.4.7");
  // "srgb": the CMFs expressed in linear sRGB primaries (IEC 61966-2-1 matrix), negative lobes
  // clipped to 0 — a physical stand-in for an sRGB-calibrated camera when no measurement exists.
  CameraSensitivity srgb = xyz;
  srgb.name = "srgb";
  srgb.source =
      "CIE 1931 2-degree CMFs -> linear sRGB primaries (IEC 61966-2-1), negatives clipped";
  for (auto& v : srgb.rgb) {
    std::array<double, 3> o{};
    for (int r = 0; r < 3; ++r) {
      double acc = 0;
      for (int c = 0; c < 3; ++c) acc += kLinearSrgbFromXyz[3 * r + c] * v[c];
      o[r] = std::max(acc, 0.0);
    }
    v = o;
  }
  out.push_back(srgb);
  out.push_back(xyz);
  out.push_back(from_table(
      embedded::camera_canon_eos_5d_mark_ii_rawtoaces_380_780_5nm, "canon-eos-5d-mark-ii",
      "AMPAS rawtoaces canon_eos_5d_mark_ii_380_780_5 (2017), via colour-science "
      "0.4.7 (A.M.P.A.S. licence)"));
  out.push_back(from_table(embedded::camera_nikon_5100_npl_380_780_5nm, "nikon-d5100",
                           "NPL measurement, Darrodi et al. 2015 JOSA A 32(3):381, via "
                           "colour-science 0.4.7 (BSD-3-Clause)"));
  out.push_back(from_table(embedded::camera_sigma_sdmerill_npl_400_680_10nm, "sigma-sd-merrill",
                           "NPL measurement, Darrodi et al. 2015 JOSA A 32(3):381, via "
                           "colour-science 0.4.7 (BSD-3-Clause)"));
  return out;
}

}  // namespace

const std::vector<CameraSensitivity>& builtin_cameras() {
  static const std::vector<CameraSensitivity> cameras = make_builtins();
  return cameras;
}

const CameraSensitivity& builtin_camera(const std::string& name) {
  for (const auto& c : builtin_cameras())
    if (c.name == name) return c;
  std::ostringstream names;
  for (const auto& c : builtin_cameras()) names << (names.tellp() > 0 ? ", " : "") << c.name;
  fail(ErrorKind::NotFound, "camera '", excerpt(name), "' is not built in (known: ", names.str(),
       ")");
}

// Published tables carry rounding noise around zero (the CIE 1931 z̄ of colour-science has
// −3.2e-22 at 651 nm): values in [−kNegativeNoise, 0) are taken as 0, anything below is an error.
constexpr double kNegativeNoise = 1e-9;

CameraSensitivity make_sensitivity(std::string name, std::vector<double> wl,
                                   std::vector<std::array<double, 3>> rgb) {
  if (wl.size() != rgb.size())
    fail(ErrorKind::InvalidArgument, "sensitivity of '", name, "': ", wl.size(),
         " wavelengths but ", rgb.size(), " rgb rows");
  if (wl.size() < 2)
    fail(ErrorKind::InvalidArgument, "sensitivity of '", name, "': count = ", wl.size(),
         ", need at least 2 samples");
  for (std::size_t i = 0; i < wl.size(); ++i) {
    if (!std::isfinite(wl[i]) || wl[i] < 300 || wl[i] > 1000)
      fail(ErrorKind::InvalidArgument, "wavelength_nm[", i, "] = ", wl[i],
           ": must be finite in [300, 1000] nm");
    if (i > 0 && !(wl[i] > wl[i - 1]))
      fail(ErrorKind::InvalidArgument, "wavelength_nm[", i, "] = ", wl[i],
           ": wavelengths must be strictly increasing (previous ", wl[i - 1], ")");
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(rgb[i][c]) || rgb[i][c] < -kNegativeNoise)
        fail(ErrorKind::InvalidArgument, "rgb[", i, "][", c, "] = ", rgb[i][c],
             ": sensitivities must be finite and >= 0");
      rgb[i][c] = std::max(rgb[i][c], 0.0);
    }
  }
  // Each channel needs a positive integral over the visible band (else Γ_c is 0/0); scaled to its
  // peak first, so that values near DBL_MAX cannot overflow the sum.
  const SpectralGrid g = make_grid(1.0);
  CameraSensitivity scaled;
  scaled.rgb = rgb;
  for (int c = 0; c < 3; ++c) {
    const std::vector<double> ch = channel_scaled_to_max(scaled, c);
    double integral = 0;
    for (std::size_t i = 0; i < g.wavelength_nm.size(); ++i)
      integral += interpolate_linear(wl, ch, g.wavelength_nm[i]) * g.trapezoid_weight_nm[i];
    if (!(integral > 0))
      fail(ErrorKind::InvalidArgument, "sensitivity of '", name, "': channel ", "rgb"[c],
           " integrates to 0 over 380-780 nm");
  }
  CameraSensitivity s;
  s.name = std::move(name);
  s.wavelength_nm = std::move(wl);
  s.rgb = std::move(rgb);
  return s;
}

CameraSensitivity parse_sensitivity_csv(const std::string& text, const std::string& origin) {
  std::vector<std::string> header;
  const std::string named = path_excerpt(origin);  // as messages name it
  auto cols = parse_numeric_csv(text, named, 4, &header);
  static const char* expected[4] = {"wavelength_nm", "r", "g", "b"};
  for (int i = 0; i < 4; ++i)
    if (lower(header[i]) != expected[i])
      fail(ErrorKind::Parse, named, ": header column ", i + 1, " is '", excerpt(header[i]),
           "', expected '", expected[i], "' (header: wavelength_nm,r,g,b)");
  std::vector<std::array<double, 3>> rgb(cols[0].size());
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = {cols[1][i], cols[2][i], cols[3][i]};
  try {
    CameraSensitivity s = make_sensitivity(origin, cols[0], rgb);
    s.source = origin;
    return s;
  } catch (const Error& e) {
    if (e.kind() == ErrorKind::OutOfMemory) throw;
    fail(ErrorKind::Parse, named, ": ", e.what());
  }
}

CameraSensitivity load_sensitivity_csv(const std::string& path) {
  // A regular file of at most kMaxCameraCsvBytes (bounded_file.hpp): /dev/zero or a FIFO is
  // refused before anything is read.
  return parse_sensitivity_csv(read_input_file(path, "camera CSV", kMaxCameraCsvBytes), path);
}

}  // namespace aerial
