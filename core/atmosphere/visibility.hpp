// Turbidity ↔ meteorological visibility at 550 nm (Koschmieder, 2 % contrast: V = 3.912 / β_sc)
// and McCartney's weather classes (paper Table 3).
#pragma once

#include "core/atmosphere/atmosphere.hpp"

namespace aerial {

constexpr double kKoschmiederConstant = 3.912;  // −ln(0.02)

double visibility_m(const Atmosphere& a);
// T for a visibility at a's height and model (a.turbidity ignored). Throws OutOfDomain when the
// visibility exceeds the T = 1 (pure Rayleigh) value.
double turbidity_from_visibility(const Atmosphere& a, double visibility_m);

enum class WeatherClass { ExceptionallyClear, VeryClear, Clear, LightHaze, Haze, Fog };
WeatherClass weather_class(const Atmosphere& a);
const char* weather_class_name(WeatherClass c);

}  // namespace aerial
