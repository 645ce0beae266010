// Atmosphere: model names, scattering coefficients, visibility, weather class.
#include "capi/src/context.hpp"
#include "capi/src/firewall.hpp"
#include "core/atmosphere/scattering.hpp"
#include "core/atmosphere/visibility.hpp"
#include "core/common/validate.hpp"

using namespace aerial;
using namespace aerial::capi;

static_assert(AERIAL_WEATHER_CLASS_EXCEPTIONALLY_CLEAR ==
              static_cast<int>(WeatherClass::ExceptionallyClear));
static_assert(AERIAL_WEATHER_CLASS_VERY_CLEAR == static_cast<int>(WeatherClass::VeryClear));
static_assert(AERIAL_WEATHER_CLASS_CLEAR == static_cast<int>(WeatherClass::Clear));
static_assert(AERIAL_WEATHER_CLASS_LIGHT_HAZE == static_cast<int>(WeatherClass::LightHaze));
static_assert(AERIAL_WEATHER_CLASS_HAZE == static_cast<int>(WeatherClass::Haze));
static_assert(AERIAL_WEATHER_CLASS_FOG == static_cast<int>(WeatherClass::Fog));

extern "C" {

aerial_status aerial_scattering_model_from_name(const char* name, int32_t* model) {
  AERIAL_TRY
  check_not_null(name, "name");
  check_not_null(model, "model");
  *model = static_cast<int32_t>(scattering_model_from_name(name));
  AERIAL_CATCH
}

const char* aerial_scattering_model_name(int32_t model) {
  if (model < 0 || model > 2) return nullptr;
  return scattering_model_name(static_cast<ScatteringModel>(model));
}

aerial_status aerial_atmosphere_defaults(aerial_atmosphere* a) {
  AERIAL_TRY
  check_not_null(a, "atmosphere");
  const Atmosphere c;  // core's defaults are the ABI's
  a->struct_size = sizeof(*a);
  a->turbidity = c.turbidity;
  a->observer_height_m = c.observer_height_m;
  a->scattering_model = static_cast<int32_t>(c.model);
  AERIAL_CATCH
}

aerial_status aerial_atmosphere_scattering_coefficients(const aerial_atmosphere* atmosphere,
                                                        double wavelength_nm,
                                                        double* beta_rayleigh_per_m,
                                                        double* beta_mie_per_m) {
  AERIAL_TRY
  const Atmosphere a = to_core_atmosphere(atmosphere, "atmosphere");
  require_range(wavelength_nm, 300.0, 1000.0, "wavelength_nm");
  check_not_null(beta_rayleigh_per_m, "beta_rayleigh_per_m");
  check_not_null(beta_mie_per_m, "beta_mie_per_m");
  *beta_rayleigh_per_m = aerial::beta_rayleigh_per_m(wavelength_nm, a.observer_height_m, a.model);
  *beta_mie_per_m =
      aerial::beta_mie_per_m(wavelength_nm, a.turbidity, a.observer_height_m, a.model);
  AERIAL_CATCH
}

aerial_status aerial_visibility_from_turbidity(const aerial_atmosphere* atmosphere,
                                               double* visibility) {
  AERIAL_TRY
  const Atmosphere a = to_core_atmosphere(atmosphere, "atmosphere");
  check_not_null(visibility, "visibility_m");
  *visibility = visibility_m(a);
  AERIAL_CATCH
}

aerial_status aerial_turbidity_from_visibility(const aerial_atmosphere* atmosphere,
                                               double visibility, double* turbidity) {
  AERIAL_TRY
  check_struct(atmosphere, "atmosphere");
  aerial_atmosphere probe = *atmosphere;
  probe.turbidity = 1.0;  // ignored on input; validate height and model
  const Atmosphere a = to_core_atmosphere(&probe, "atmosphere");
  check_not_null(turbidity, "turbidity");
  *turbidity = turbidity_from_visibility(a, visibility);
  AERIAL_CATCH
}

aerial_status aerial_atmosphere_weather_class(const aerial_atmosphere* atmosphere,
                                              int32_t* weather_class) {
  AERIAL_TRY
  const Atmosphere a = to_core_atmosphere(atmosphere, "atmosphere");
  check_not_null(weather_class, "weather_class");
  *weather_class = static_cast<int32_t>(aerial::weather_class(a));
  AERIAL_CATCH
}

const char* aerial_weather_class_name(int32_t c) {
  if (c < 0 || c > 5) return nullptr;
  return weather_class_name(static_cast<WeatherClass>(c));
}

aerial_status aerial_weather_class_from_name(const char* name, int32_t* weather_class) {
  AERIAL_TRY
  static const char* const names[] = {weather_class_name(WeatherClass::ExceptionallyClear),
                                      weather_class_name(WeatherClass::VeryClear),
                                      weather_class_name(WeatherClass::Clear),
                                      weather_class_name(WeatherClass::LightHaze),
                                      weather_class_name(WeatherClass::Haze),
                                      weather_class_name(WeatherClass::Fog)};
  enum_from_name(names, 6, name, weather_class, "weather_class");
  AERIAL_CATCH
}

}  // extern "C"
