#include "core/spectral/grid.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"

namespace aerial {

constexpr double kMinWavelengthStep_nm = 0.01;

SpectralGrid make_grid(double step_nm) {
  const double span = kVisibleMax_nm - kVisibleMin_nm;
  // At least 0.01 nm (40001 wavelengths): a smaller step (400/2^31) overflowed the count.
  if (!std::isfinite(step_nm) || step_nm < kMinWavelengthStep_nm || step_nm > span)
    fail(ErrorKind::InvalidArgument, "wavelength_step_nm = ", step_nm, ": must be in [",
         kMinWavelengthStep_nm, ", 400]");
  const double n = span / step_nm;
  if (std::fabs(n - std::round(n)) > 1e-9)
    fail(ErrorKind::InvalidArgument, "wavelength_step_nm = ", step_nm,
         ": must divide 400 nm (e.g. 1, 2, 5, 10, 20)");
  const int count = static_cast<int>(std::round(n)) + 1;
  SpectralGrid g;
  g.wavelength_nm.resize(count);
  g.trapezoid_weight_nm.assign(count, step_nm);
  for (int i = 0; i < count; ++i) g.wavelength_nm[i] = kVisibleMin_nm + step_nm * i;
  g.trapezoid_weight_nm.front() = g.trapezoid_weight_nm.back() = 0.5 * step_nm;
  return g;
}

double interpolate_linear(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (x.empty() || at < x.front() || at > x.back()) return 0.0;
  auto it = std::upper_bound(x.begin(), x.end(), at);
  if (it == x.end()) return y.back();
  const std::size_t i = static_cast<std::size_t>(it - x.begin());
  if (i == 0) return y.front();
  const double t = (at - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + t * (y[i] - y[i - 1]);
}

std::vector<double> channel_scaled_to_max(const CameraSensitivity& camera, int c) {
  double peak = 0;
  for (const auto& v : camera.rgb) peak = std::max(peak, v[c]);
  std::vector<double> ch(camera.rgb.size());
  for (std::size_t i = 0; i < ch.size(); ++i) ch[i] = peak > 0 ? camera.rgb[i][c] / peak : 0.0;
  return ch;
}

CameraResponse make_response(const CameraSensitivity& camera, const SpectralGrid& grid) {
  CameraResponse r;
  r.wavelength_nm = grid.wavelength_nm;
  for (int c = 0; c < 3; ++c) {
    const std::vector<double> ch = channel_scaled_to_max(camera, c);
    std::vector<double>& w = r.weight[c];
    w.resize(grid.wavelength_nm.size());
    double total = 0;
    for (std::size_t i = 0; i < w.size(); ++i) {
      w[i] = interpolate_linear(camera.wavelength_nm, ch, grid.wavelength_nm[i]) *
             grid.trapezoid_weight_nm[i];
      total += w[i];
    }
    if (!(total > 0))
      fail(ErrorKind::InvalidArgument, "camera '", camera.name, "': channel ", "rgb"[c],
           " has no weight on the ", grid.wavelength_nm.size(), "-point grid (step ",
           grid.wavelength_nm.size() > 1 ? grid.wavelength_nm[1] - grid.wavelength_nm[0] : 0.0,
           " nm); use a finer wavelength_step_nm");
    for (double& v : w) v /= total;
  }
  return r;
}

}  // namespace aerial
