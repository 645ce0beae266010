#include "core/atmosphere/visibility.hpp"

#include "core/atmosphere/scattering.hpp"
#include "core/common/error.hpp"
#include "core/common/validate.hpp"

namespace aerial {

double visibility_m(const Atmosphere& a) {
  check_atmosphere(a);
  const double beta =
      beta_rayleigh_per_m(kReferenceWavelength_nm, a.observer_height_m, a.model) +
      beta_mie_per_m(kReferenceWavelength_nm, a.turbidity, a.observer_height_m, a.model);
  return kKoschmiederConstant / beta;
}

double turbidity_from_visibility(const Atmosphere& a, double visibility) {
  require_positive(visibility, "visibility_m");
  Atmosphere probe = a;
  probe.turbidity = 1.0;
  check_atmosphere(probe);
  const double h = a.observer_height_m;
  const double beta_needed = kKoschmiederConstant / visibility;
  const double beta_r = beta_rayleigh_per_m(kReferenceWavelength_nm, h, a.model);
  const double mie_1 = beta_mie_per_m(kReferenceWavelength_nm, 1.0, h, a.model);
  const double slope = beta_mie_per_m_per_turbidity(kReferenceWavelength_nm, h, a.model);
  const double T = 1.0 + (beta_needed - beta_r - mie_1) / slope;
  if (T < 1.0)
    fail(ErrorKind::OutOfDomain, "visibility_m = ", visibility,
         ": longer than the pure-Rayleigh visibility ", kKoschmiederConstant / (beta_r + mie_1),
         " m at this height (T would be < 1)");
  if (T > kTurbidityMax)
    fail(ErrorKind::OutOfDomain, "visibility_m = ", visibility, ": needs T = ", T, " > ",
         kTurbidityMax, " in model ", scattering_model_name(a.model));
  return T;
}

// McCartney (1976) classes by β_M at 550 nm (paper Table 3), km⁻¹ bounds.
WeatherClass weather_class(const Atmosphere& a) {
  check_atmosphere(a);
  const double beta_km =
      1000.0 * beta_mie_per_m(kReferenceWavelength_nm, a.turbidity, a.observer_height_m, a.model);
  // Half a unit in the last printed digit absorbs the rounding of the 0.0639 anchor (T = 1.6).
  const double eps = 5e-5;
  if (beta_km <= 0.0639 + eps) return WeatherClass::ExceptionallyClear;
  if (beta_km <= 0.1819) return WeatherClass::VeryClear;
  if (beta_km <= 0.3769) return WeatherClass::Clear;
  if (beta_km <= 0.9399) return WeatherClass::LightHaze;
  if (beta_km <= 1.9459) return WeatherClass::Haze;
  return WeatherClass::Fog;
}

const char* weather_class_name(WeatherClass c) {
  switch (c) {
    case WeatherClass::ExceptionallyClear:
      return "exceptionally clear";
    case WeatherClass::VeryClear:
      return "very clear";
    case WeatherClass::Clear:
      return "clear";
    case WeatherClass::LightHaze:
      return "light haze";
    case WeatherClass::Haze:
      return "haze";
    case WeatherClass::Fog:
      return "fog";
  }
  return nullptr;
}

}  // namespace aerial
