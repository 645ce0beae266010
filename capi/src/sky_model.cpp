// Preetham sky model queries.
#include "capi/src/firewall.hpp"
#include "core/sky/preetham.hpp"

using namespace aerial;
using namespace aerial::capi;

namespace {
Direction dir(aerial_direction d) { return Direction{d.zenith_rad, d.azimuth_rad}; }
}  // namespace

extern "C" {

aerial_status aerial_sky_luminance_ratio(double turbidity, aerial_direction sun,
                                         aerial_direction view, aerial_direction reference,
                                         double* ratio) {
  AERIAL_TRY
  check_not_null(ratio, "ratio");
  *ratio = luminance_ratio(turbidity, dir(sun), dir(view), dir(reference));
  AERIAL_CATCH
}

aerial_status aerial_sky_xyY(double turbidity, aerial_direction sun, aerial_direction view,
                             double xyY[3]) {
  AERIAL_TRY
  check_not_null(xyY, "xyY");
  const auto c = sky_xyY(turbidity, dir(sun), dir(view));
  for (int i = 0; i < 3; ++i) xyY[i] = c[i];
  AERIAL_CATCH
}

aerial_status aerial_sky_zenith_xyY(double turbidity, double sun_zenith_rad, double xyY[3]) {
  AERIAL_TRY
  check_not_null(xyY, "xyY");
  check_sky_turbidity(turbidity);
  check_above_horizon(Direction{sun_zenith_rad, 0.0}, "sun");
  const auto xy = zenith_chromaticity(turbidity, sun_zenith_rad);
  const double Y = zenith_luminance_cd_per_m2(turbidity, sun_zenith_rad);
  xyY[0] = xy[0];
  xyY[1] = xy[1];
  xyY[2] = Y;
  AERIAL_CATCH
}

}  // extern "C"
