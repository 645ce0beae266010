#include "core/estimate/sky_sampler.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"
#include "core/common/srgb.hpp"
#include "core/common/validate.hpp"
#include "core/common/work_counters.hpp"
#include "core/estimate/random.hpp"

namespace aerial {
namespace {

// σ of Y = w·RGB from the frame's own quantisation (uniform rounding error: step / √12 per
// channel).
double luminance_sigma(const ImageView& f, int x, int y, const std::array<double, 3>& w) {
  constexpr double kInvSqrt12 = 0.28867513459481287;
  double var = 0;
  if (is_float(f.format)) {
    const float* p = f.row<float>(y) + static_cast<std::ptrdiff_t>(x) * channel_count(f.format);
    for (int c = 0; c < 3; ++c) {
      const double d =
          std::max(std::fabs(static_cast<double>(p[c])), 1e-30) * 0x1.0p-24 * kInvSqrt12;
      var += w[c] * w[c] * d * d;
    }
  } else {
    int code[3];
    read_codes(f, x, y, code);
    const auto& t = srgb_decode_table();
    for (int c = 0; c < 3; ++c) {
      double step = 1.0 / 255.0;
      if (f.transfer == Transfer::Srgb) {
        const int lo = std::max(code[c] - 1, 0), hi = std::min(code[c] + 1, 255);
        step = (t[hi] - t[lo]) / (hi - lo);
      }
      const double d = step * kInvSqrt12;
      var += w[c] * w[c] * d * d;
    }
  }
  return std::sqrt(std::max(var, 1e-300));
}

// The same through a camera profile: 8-bit, the code step through its table (step_rgb); float,
// float32 rounding of the linear value.
double profile_luminance_sigma(const ImageView& f, const std::array<double, 3>& rgb,
                               const std::array<double, 3>& step_rgb,
                               const std::array<double, 3>& w) {
  constexpr double kInvSqrt12 = 0.28867513459481287;
  double var = 0;
  for (int c = 0; c < 3; ++c) {
    const double d = is_float(f.format)
                         ? std::max(std::fabs(rgb[c]), 1e-30) * 0x1.0p-24 * kInvSqrt12
                         : step_rgb[c] * kInvSqrt12;
    var += w[c] * w[c] * d * d;
  }
  return std::sqrt(std::max(var, 1e-300));
}

}  // namespace

std::vector<SkySample> sample_sky(const ImageView& frame, const Projector& projector,
                                  const Direction& sun, const SkySamplerOptions& o,
                                  SkySamplerReport* report) {
  check_sky_frame(frame, "sky");
  const Projection& p = projector.projection();
  if (p.width != frame.width || p.height != frame.height)
    fail(ErrorKind::InvalidArgument, "projection size ", p.width, "x", p.height,
         ": must equal the frame size ", frame.width, "x", frame.height);
  if (o.sample_count <= 0 || o.sample_count > kMaxSampleCount)
    fail(ErrorKind::InvalidArgument, "sample_count = ", o.sample_count, ": must be in [1, ",
         kMaxSampleCount, "]");
  require_range(o.min_elevation_rad, -M_PI / 2, M_PI / 2, "min_elevation_rad");
  require_range(o.sun_exclusion_rad, 0, M_PI, "sun_exclusion_rad");
  require_finite(o.saturation_level, "saturation_level");
  require_finite(o.dark_level, "dark_level");
  for (int c = 0; c < 3; ++c)
    if (!(std::fabs(o.luminance_weights[c]) <= kMaxLuminanceWeight))
      fail(ErrorKind::InvalidArgument, "luminance_weights[", c, "] = ", o.luminance_weights[c],
           ": must be finite with |w| <= ", kMaxLuminanceWeight,
           " (the Y row of the camera's RGB to XYZ matrix; Rec. 709: 0.2126, 0.7152, 0.0722)");
  if (o.mask) {
    if (o.mask->data == nullptr) fail(ErrorKind::InvalidArgument, "sky_mask->data is NULL");
    if (o.mask->format != PixelFormat::R8)
      fail(ErrorKind::InvalidArgument, "sky_mask->format: expected R8 (0 = not sky)");
    if (o.mask->width != frame.width || o.mask->height != frame.height)
      fail(ErrorKind::InvalidArgument, "sky_mask size ", o.mask->width, "x", o.mask->height,
           ": must equal the frame size ", frame.width, "x", frame.height);
  }
  const glm::dvec3 sun_v = to_vector(sun);
  const double sin_min_elevation = std::sin(o.min_elevation_rad);
  const bool eight_bit = !is_float(frame.format);
  // code/255 ≥ level: any level above 1 rejects no code, any below 0 every code. Clamped to
  // [-1, 2] (same meaning) so that the integer code threshold cannot overflow (≥ 8.4e6 wrapped to
  // a negative code: every sample "saturated").
  const double saturation_level = std::min(std::max(o.saturation_level, -1.0), 2.0);
  const int saturation_code = static_cast<int>(std::ceil(saturation_level * 255.0 - 1e-9));
  const long long budget = std::min(1000LL * o.sample_count + 100000, kMaxSampleDraws);

  SkySamplerReport r;
  if (eight_bit && o.exclude_bloom)
    r.bloom_rad = bloom_radius(frame, projector, sun_v, saturation_code);
  const double cos_exclusion = std::cos(std::max(o.sun_exclusion_rad, r.bloom_rad));
  std::vector<SkySample> out;
  out.reserve(o.sample_count);
  SplitMix64 rng(o.seed);
  const int W = frame.width, H = frame.height;
  while (static_cast<int>(out.size()) < o.sample_count && r.draws < budget) {
    ++r.draws;
    const int x = static_cast<int>(rng.below(W));
    const int y = static_cast<int>(rng.below(H));
    glm::dvec3 v;
    if (!projector.pixel_to_vector(x + 0.5, y + 0.5, &v)) {
      ++r.outside;
      continue;
    }
    v = glm::normalize(v);
    if (!(v.z > sin_min_elevation) || v.z <= 0) {
      ++r.low;
      continue;
    }
    if (o.mask && o.mask->row<unsigned char>(y)[x] == 0) {
      ++r.masked;
      continue;
    }
    if (glm::dot(v, sun_v) >= cos_exclusion) {
      ++r.near_sun;
      continue;
    }
    if (eight_bit) {
      int c[3];
      read_codes(frame, x, y, c);
      if (std::max({c[0], c[1], c[2]}) >= saturation_code) {
        ++r.saturated;
        continue;
      }
    }
    std::array<double, 3> rgb, step_rgb{0, 0, 0};
    if (o.profile) {
      if (!profile_linear_rgb(*o.profile, frame, x, y, &rgb, &step_rgb)) {
        ++r.saturated;
        continue;
      }
    } else {
      rgb = read_linear_rgb(frame, x, y);
    }
    const double Y = o.luminance_weights[0] * rgb[0] + o.luminance_weights[1] * rgb[1] +
                     o.luminance_weights[2] * rgb[2];
    if (!std::isfinite(Y)) {
      ++r.not_finite;
      continue;
    }
    if (!(Y > o.dark_level)) {
      ++r.dark;
      continue;
    }
    const double sigma = o.profile
                             ? profile_luminance_sigma(frame, rgb, step_rgb, o.luminance_weights)
                             : luminance_sigma(frame, x, y, o.luminance_weights);
    out.push_back({v, Y, sigma, rgb});
  }
  count_work(work_counters().sky_draws, r.draws);
  if (report) *report = r;
  return out;
}

double bloom_radius(const ImageView& frame, const Projector& projector, const glm::dvec3& sun,
                    int saturation_code) {
  // An orthonormal frame about the sun: ring points are cos γ·s + sin γ·(cos t·e1 + sin t·e2).
  const glm::dvec3 helper = std::fabs(sun.z) < 0.9 ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0);
  const glm::dvec3 e1 = glm::normalize(glm::cross(sun, helper)), e2 = glm::cross(sun, e1);
  const int rings = static_cast<int>(std::lround(kBloomMaxRad / kBloomRingRad));
  for (int k = 0; k < rings; ++k) {
    const double g = (k + 0.5) * kBloomRingRad;
    int seen = 0, clipped = 0;
    for (int j = 0; j < kBloomRingPixels; ++j) {
      const double t = 2 * M_PI * (j + 0.5) / kBloomRingPixels;
      const glm::dvec3 v = std::cos(g) * sun + std::sin(g) * (std::cos(t) * e1 + std::sin(t) * e2);
      if (v.z <= 0) continue;
      double x, y;
      if (!projector.vector_to_pixel(v, &x, &y)) continue;
      const int xi = static_cast<int>(std::floor(x)), yi = static_cast<int>(std::floor(y));
      if (xi < 0 || yi < 0 || xi >= frame.width || yi >= frame.height) continue;
      int c[3];
      read_codes(frame, xi, yi, c);
      ++seen;
      clipped += std::max({c[0], c[1], c[2]}) >= saturation_code;
    }
    // A ring out of view says nothing; the first ring in view with few clipped pixels ends it.
    if (seen == 0) continue;
    if (clipped < kBloomSaturatedFraction * seen) return k * kBloomRingRad;
  }
  return kBloomMaxRad;
}

}  // namespace aerial
