#include "core/atmosphere/atmosphere.hpp"

#include <cmath>
#include <string>

#include "core/common/bounded_file.hpp"
#include "core/common/error.hpp"
#include "core/common/validate.hpp"

namespace aerial {

void check_atmosphere(const Atmosphere& a, const char* what) {
  const std::string w(what);
  require_finite(a.turbidity, (w + ".turbidity").c_str());
  if (a.turbidity < 1.0)
    fail(ErrorKind::OutOfDomain, w, ".turbidity = ", a.turbidity,
         ": turbidity is (t_R + t_M) / t_R >= 1 by definition (Eq. 5)");
  if (a.turbidity > kTurbidityMax)
    fail(ErrorKind::OutOfDomain, w, ".turbidity = ", a.turbidity, ": above ", kTurbidityMax,
         " (dense fog; the scattering models are not meant for it)");
  require_range(a.observer_height_m, kObserverHeightMin_m, kObserverHeightMax_m,
                (w + ".observer_height_m").c_str());
  const int m = static_cast<int>(a.model);
  if (m < 0 || m > 2)
    fail(ErrorKind::InvalidArgument, w, ".model = ", m,
         ": expected 0 (morales2014), 1 (zhao) or 2 (preetham1999)");
}

ScatteringModel scattering_model_from_name(const std::string& name) {
  if (name == "morales2014") return ScatteringModel::Morales2014;
  if (name == "zhao") return ScatteringModel::Zhao;
  if (name == "preetham1999") return ScatteringModel::Preetham1999;
  fail(ErrorKind::NotFound, "model '", excerpt(name),
       "': expected morales2014, zhao or preetham1999");
}

const char* scattering_model_name(ScatteringModel m) {
  switch (m) {
    case ScatteringModel::Morales2014:
      return "morales2014";
    case ScatteringModel::Zhao:
      return "zhao";
    case ScatteringModel::Preetham1999:
      return "preetham1999";
  }
  return nullptr;
}

}  // namespace aerial
