// Sky model queries: Preetham, Hosek–Wilkie, the attenuation turbidity of a Hosek–Wilkie sky.
#include "core/sky/sky_model.hpp"

#include "capi/src/firewall.hpp"
#include "core/common/validate.hpp"
#include "core/estimate/attenuation_turbidity.hpp"
#include "core/sky/hosek_wilkie.hpp"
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
  const auto c = zenith_xyY(turbidity, sun_zenith_rad);
  for (int i = 0; i < 3; ++i) xyY[i] = c[i];
  AERIAL_CATCH
}

const char* aerial_sky_model_name(int32_t sky_model) {
  if (sky_model != AERIAL_SKY_MODEL_PREETHAM && sky_model != AERIAL_SKY_MODEL_HOSEK_WILKIE)
    return nullptr;
  return sky_model_name(static_cast<SkyModel>(sky_model));
}

aerial_status aerial_sky_model_from_name(const char* name, int32_t* sky_model) {
  AERIAL_TRY
  static const char* const names[] = {sky_model_name(SkyModel::Preetham),
                                      sky_model_name(SkyModel::HosekWilkie)};
  enum_from_name(names, 2, name, sky_model, "sky_model");
  AERIAL_CATCH
}

aerial_status aerial_sky_hosek_wilkie_xyz(double turbidity, double ground_albedo,
                                          double sun_elevation_rad, double view_zenith_rad,
                                          double gamma_rad, double xyz[3]) {
  AERIAL_TRY
  check_not_null(xyz, "xyz");
  const auto v =
      hosek_wilkie_xyz(turbidity, ground_albedo, sun_elevation_rad, view_zenith_rad, gamma_rad);
  for (int i = 0; i < 3; ++i) xyz[i] = v[i];
  AERIAL_CATCH
}

aerial_status aerial_attenuation_turbidity_from_hosek_wilkie(double turbidity, double ground_albedo,
                                                             double sun_zenith_rad,
                                                             double* attenuation_turbidity) {
  AERIAL_TRY
  check_not_null(attenuation_turbidity, "attenuation_turbidity");
  require_finite(sun_zenith_rad, "sun_zenith_rad");
  *attenuation_turbidity = preetham_equivalent(turbidity, ground_albedo, sun_zenith_rad).turbidity;
  AERIAL_CATCH
}

}  // extern "C"
