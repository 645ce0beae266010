// Sky synthesis into a sky frame of any projection (tests, the demo, weather previews; paper
// Fig. 6 and 10), for either sky model. Colour per pixel: Preetham xyY (Eq. 6 for Y, x and y) or
// Hosek–Wilkie XYZ (docs/equations.md §6, F·L_M·683) → XYZ in kcd/m² → linear sRGB (IEC 61966-2-1
// matrix) × exposure; 8-bit formats are sRGB-encoded after clamping to [0, 1], float formats keep
// linear values (negative out-of-gamut values are clamped to 0). Pixels whose direction is outside
// the projection or at/below the horizon are black.
#pragma once

#include "core/camera/projection.hpp"
#include "core/common/direction.hpp"
#include "core/common/image_view.hpp"
#include "core/sky/sky_model.hpp"

namespace aerial {

// Largest exposure render_sky accepts: exposure · XYZ (kcd/m²) stays a finite float.
constexpr double kMaxSkyExposure = 1e30;

struct SkyRenderParams {
  SkyModel sky_model = SkyModel::Preetham;
  double ground_albedo = kDefaultGroundAlbedo;  // Hosek–Wilkie only
  double turbidity = 2.5;
  Direction sun{M_PI / 4, M_PI};
  double exposure = 0.05;
};

// Renders into image (RGB8, RGBA8, BGR8 sRGB-encoded, or linear codes if image.transfer is Linear;
// RGB32F, RGBA32F linear; alpha = opaque). The projection's size must equal the image's. Returns
// the peak luminance Y in cd/m². Throws OutOfDomain for T, albedo or a sun outside the sky model's
// domain, InvalidArgument for an exposure outside (0, kMaxSkyExposure].
double render_sky(const SkyRenderParams& params, const Projection& projection,
                  const ImageView& image);

}  // namespace aerial
