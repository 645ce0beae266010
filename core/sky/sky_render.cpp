#include "core/sky/sky_render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/common/error.hpp"
#include "core/common/srgb.hpp"
#include "core/common/validate.hpp"
#include "core/sky/hosek_wilkie.hpp"
#include "core/sky/perez.hpp"
#include "core/sky/preetham.hpp"

namespace aerial {

double render_sky(const SkyRenderParams& params, const Projection& projection,
                  const ImageView& image) {
  check_sky_model(params.sky_model);
  const bool hosek = params.sky_model == SkyModel::HosekWilkie;
  if (hosek) {  // its domain: suns from the horizon (zenith π/2 included) to the zenith
    require_finite(params.sun.zenith_rad, "sun.zenith_rad");
    require_finite(params.sun.azimuth_rad, "sun.azimuth_rad");
    check_hosek_domain(params.turbidity, params.ground_albedo, M_PI / 2 - params.sun.zenith_rad);
  } else {
    check_above_horizon(params.sun, "sun");
    check_sky_turbidity(params.turbidity);
  }
  require_positive(params.exposure, "exposure");
  // linear RGB = exposure · XYZ (kcd/m²; a clear sky's peak is ~1e2): beyond kMaxSkyExposure the
  // texels would overflow float (1e39 gave inf).
  if (params.exposure > kMaxSkyExposure)
    fail(ErrorKind::InvalidArgument, "exposure = ", params.exposure,
         ": must be in (0, 1e30] (larger exposures overflow the texels)");
  if (image.data == nullptr) fail(ErrorKind::InvalidArgument, "image.data is NULL");
  if (projection.width != image.width || projection.height != image.height)
    fail(ErrorKind::InvalidArgument, "projection size ", projection.width, "x", projection.height,
         ": must equal the image size ", image.width, "x", image.height);
  const PixelFormat f = image.format;
  if (f == PixelFormat::R32F || f == PixelFormat::R8)
    fail(ErrorKind::InvalidArgument, "image.format: the sky needs an RGB(A) format");
  // Float texels are linear radiance (as the renderer takes them): a float view tagged sRGB would
  // be written linear values under an sRGB tag, so it is refused, as aerial_render_* refuse it.
  if (is_float(f) && image.transfer == Transfer::Srgb)
    fail(ErrorKind::Unsupported,
         "image.transfer = srgb with a float format: float sky images are linear (use "
         "AERIAL_TRANSFER_FUNCTION_LINEAR, or an 8-bit format for sRGB)");
  const Projector projector(projection);

  // Everything that depends only on T and the sun, once (Eq. 6: Y = Y_z·F(θ,γ)/F(0,θ_s)).
  const double T = params.turbidity;
  const double theta_s = params.sun.zenith_rad;
  const PerezCoefficients kY = perez_coefficients(PerezChannel::Y, T);
  const PerezCoefficients kx = perez_coefficients(PerezChannel::x, T);
  const PerezCoefficients ky = perez_coefficients(PerezChannel::y, T);
  double nY = 0, nx = 0, ny = 0;
  double hp[3][kHosekParams + 1];
  if (hosek) {
    for (int c = 0; c < 3; ++c)
      hosek_channel_params(c, T, params.ground_albedo, M_PI / 2 - theta_s, hp[c]);
  } else {
    const double Yz_kcd = zenith_luminance_cd_per_m2(T, theta_s) / 1000.0;
    const auto xz = zenith_chromaticity(T, theta_s);
    nY = Yz_kcd / perez_F(kY, 1.0, theta_s);
    nx = xz[0] / perez_F(kx, 1.0, theta_s);
    ny = xz[1] / perez_F(ky, 1.0, theta_s);
  }
  const glm::dvec3 sun = to_vector(params.sun);
  const auto& M = kLinearSrgbFromXyz;
  const bool is8 = !is_float(f);
  const int channels = channel_count(f);
  const bool bgr = f == PixelFormat::BGR8;
  const bool srgb8 = image.transfer == Transfer::Srgb;
  double luminance_max = 0;

  for (int j = 0; j < image.height; ++j) {
    unsigned char* row8 = image.row<unsigned char>(j);
    float* rowf = image.row<float>(j);
    for (int i = 0; i < image.width; ++i) {
      double rgb[3] = {0, 0, 0};
      glm::dvec3 v;
      if (projector.pixel_to_vector(i + 0.5, j + 0.5, &v) && v.z > 0) {
        const double cos_theta = v.z / glm::length(v);
        const double cos_gamma = std::clamp(glm::dot(glm::normalize(v), sun), -1.0, 1.0);
        const double gamma = std::acos(cos_gamma);
        double X = 0, Y = 0, Z = 0;
        bool valid = true;
        if (hosek) {
          double xyz[3];
          for (int c = 0; c < 3; ++c)
            xyz[c] = std::max(0.0, kHosekLuminousEfficacy / 1000.0 * hp[c][kHosekParams] *
                                       hosek_F(hp[c], cos_theta, gamma, cos_gamma));
          X = xyz[0], Y = xyz[1], Z = xyz[2];
        } else {
          Y = std::max(0.0, nY * perez_F(kY, cos_theta, gamma));
          const double x = nx * perez_F(kx, cos_theta, gamma);
          const double y = ny * perez_F(ky, cos_theta, gamma);
          valid = y > 0;
          if (valid) X = x / y * Y, Z = (1.0 - x - y) / y * Y;
        }
        luminance_max = std::max(luminance_max, 1000.0 * Y);
        if (valid) {
          for (int c = 0; c < 3; ++c)
            rgb[c] = std::max(
                0.0, params.exposure * (M[3 * c] * X + M[3 * c + 1] * Y + M[3 * c + 2] * Z));
        }
      }
      if (is8) {
        unsigned char* px = row8 + static_cast<std::ptrdiff_t>(i) * channels;
        for (int c = 0; c < 3; ++c)
          px[bgr ? 2 - c : c] =
              srgb8 ? srgb_encode_u8(static_cast<float>(std::min(rgb[c], 1.0)))
                    : static_cast<unsigned char>(std::lround(255.0 * std::min(rgb[c], 1.0)));
        if (channels == 4) px[3] = 255;
      } else {
        float* px = rowf + static_cast<std::ptrdiff_t>(i) * channels;
        for (int c = 0; c < 3; ++c) px[c] = static_cast<float>(rgb[c]);
        if (channels == 4) px[3] = 1.0f;
      }
    }
  }
  return luminance_max;
}

}  // namespace aerial
