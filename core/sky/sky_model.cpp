#include "core/sky/sky_model.hpp"

#include "core/common/error.hpp"
#include "core/common/validate.hpp"
#include "core/sky/perez.hpp"

namespace aerial {

const char* sky_model_name(SkyModel model) {
  switch (model) {
    case SkyModel::Preetham:
      return "preetham";
    case SkyModel::HosekWilkie:
      return "hosek-wilkie";
  }
  return nullptr;
}

double sky_model_turbidity_min(SkyModel model) {
  return model == SkyModel::HosekWilkie ? kHosekTurbidityMin : kSkyTurbidityMin;
}

double sky_model_turbidity_max(SkyModel model) {
  return model == SkyModel::HosekWilkie ? kHosekTurbidityMax : kSkyTurbidityMax;
}

void check_sky_model(SkyModel model, const char* what) {
  if (sky_model_name(model) == nullptr)
    fail(ErrorKind::InvalidArgument, what, " = ", static_cast<int>(model),
         ": expected 0 (preetham) or 1 (hosek-wilkie)");
}

void check_ground_albedo(double albedo, const char* what) {
  require_range(albedo, kHosekAlbedoMin, kHosekAlbedoMax, what);
}

}  // namespace aerial
