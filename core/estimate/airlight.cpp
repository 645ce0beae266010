#include "core/estimate/airlight.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"
#include "core/common/validate.hpp"
#include "core/estimate/random.hpp"
#include "core/estimate/sky_sampler.hpp"

namespace aerial {
namespace {

double percentile_of(std::vector<double>* v, double percentile) {
  const std::size_t n = v->size();
  std::size_t k = static_cast<std::size_t>(std::ceil(percentile / 100.0 * n));
  k = std::clamp<std::size_t>(k, 1, n) - 1;
  std::nth_element(v->begin(), v->begin() + k, v->end());
  return (*v)[k];
}

struct BandPixel {
  double azimuth;
  std::array<double, 3> rgb;
};

std::vector<BandPixel> band_pixels(const ImageView& frame, const Projector& projector,
                                   double band_rad, double percentile, const ImageView* mask,
                                   int samples, std::uint64_t seed,
                                   const CameraProfile* profile = nullptr) {
  check_sky_frame(frame, "sky");
  const Projection& p = projector.projection();
  if (p.width != frame.width || p.height != frame.height)
    fail(ErrorKind::InvalidArgument, "projection size ", p.width, "x", p.height,
         ": must equal the frame size ", frame.width, "x", frame.height);
  require_range(band_rad, 1e-6, M_PI / 2, "band_rad");
  require_finite(percentile, "percentile");
  if (!(percentile > 0 && percentile <= 100))
    fail(ErrorKind::InvalidArgument, "percentile = ", percentile, ": must be in (0, 100]");
  if (mask && (mask->format != PixelFormat::R8 || mask->width != frame.width ||
               mask->height != frame.height || mask->data == nullptr))
    fail(ErrorKind::InvalidArgument, "mask: expected an R8 view of the frame's size");
  // Random directions uniform in solid angle over the band (azimuth uniform, sin(elevation)
  // uniform in [0, sin band]) mapped to pixels: every draw lands in the band, whatever the
  // projection, and only the drawn pixels are read.
  const double sin_band = std::sin(band_rad);
  SplitMix64 rng(seed);
  std::vector<BandPixel> out;
  out.reserve(samples);
  for (int draw = 0; draw < 4 * samples && static_cast<int>(out.size()) < samples; ++draw) {
    const double az = 2 * M_PI * rng.uniform();
    const double sin_e = sin_band * rng.uniform(), cos_e = std::sqrt(1 - sin_e * sin_e);
    double fx, fy;
    if (!projector.vector_to_pixel({cos_e * std::sin(az), cos_e * std::cos(az), sin_e}, &fx, &fy))
      continue;
    const int x = std::min(static_cast<int>(fx), frame.width - 1);
    const int y = std::min(static_cast<int>(fy), frame.height - 1);
    if (mask && mask->row<unsigned char>(y)[x] == 0) continue;
    std::array<double, 3> rgb;
    if (profile) {
      if (!profile_linear_rgb(*profile, frame, x, y, &rgb, nullptr)) continue;
    } else {
      rgb = read_linear_rgb(frame, x, y);
    }
    if (!std::isfinite(rgb[0]) || !std::isfinite(rgb[1]) || !std::isfinite(rgb[2])) continue;
    out.push_back({az, rgb});
  }
  if (out.empty())
    fail(ErrorKind::NoData, "airlight: no sky pixel of the frame lies between elevation 0 and ",
         band_rad, " rad");
  return out;
}

std::array<double, 3> percentile_rgb(const std::vector<BandPixel>& px, double percentile) {
  std::array<double, 3> out{};
  std::vector<double> v(px.size());
  for (int c = 0; c < 3; ++c) {
    for (std::size_t i = 0; i < px.size(); ++i) v[i] = px[i].rgb[c];
    out[c] = percentile_of(&v, percentile);
  }
  return out;
}

}  // namespace

std::array<double, 3> estimate_airlight(const ImageView& frame, const Projector& projector,
                                        double band_rad, double percentile, const ImageView* mask,
                                        int samples, std::uint64_t seed) {
  return estimate_airlight_through(frame, projector, band_rad, percentile, mask, samples, seed,
                                   nullptr);
}

std::array<double, 3> estimate_airlight_through(const ImageView& frame, const Projector& projector,
                                                double band_rad, double percentile,
                                                const ImageView* mask, int samples,
                                                std::uint64_t seed, const CameraProfile* profile) {
  return percentile_rgb(
      band_pixels(frame, projector, band_rad, percentile, mask, samples, seed, profile),
      percentile);
}

std::vector<double> estimate_airlight_ring(const ImageView& frame, const Projector& projector,
                                           double band_rad, double percentile, int count,
                                           const ImageView* mask, int samples, std::uint64_t seed) {
  if (count < 1 || count > 4096)
    fail(ErrorKind::InvalidArgument, "ring count = ", count, ": must be in [1, 4096]");
  const auto px = band_pixels(frame, projector, band_rad, percentile, mask, samples, seed);
  const auto all = percentile_rgb(px, percentile);
  std::vector<std::vector<BandPixel>> sectors(count);
  for (const auto& p : px) {
    int k = static_cast<int>(std::floor(p.azimuth / (2 * M_PI) * count + 0.5)) % count;
    sectors[k].push_back(p);
  }
  std::vector<double> out(3 * count);
  for (int k = 0; k < count; ++k) {
    const auto v = sectors[k].empty() ? all : percentile_rgb(sectors[k], percentile);
    for (int c = 0; c < 3; ++c) out[3 * k + c] = v[c];
  }
  return out;
}

}  // namespace aerial
