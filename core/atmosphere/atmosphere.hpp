// The atmosphere the library renders through: turbidity, observer height and scattering model.
#pragma once

#include <string>

namespace aerial {

enum class ScatteringModel { Morales2014 = 0, Zhao = 1, Preetham1999 = 2 };

struct Atmosphere {
  double turbidity = 2.0;          // T ≥ 1 (Eq. 5)
  double observer_height_m = 0.0;  // h0
  ScatteringModel model = ScatteringModel::Morales2014;
};

constexpr double kObserverHeightMin_m = -500.0;
constexpr double kObserverHeightMax_m = 20000.0;
constexpr double kTurbidityMax = 100.0;  // scattering models accept T ∈ [1, 100]

// Throws InvalidArgument/OutOfDomain naming `what`.turbidity etc.
void check_atmosphere(const Atmosphere& a, const char* what = "atmosphere");

ScatteringModel scattering_model_from_name(const std::string& name);  // throws NotFound
const char* scattering_model_name(ScatteringModel m);

}  // namespace aerial
