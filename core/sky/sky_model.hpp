// The sky models the library can fit and render, and their domains. One definition of each
// bound: core/common/constants.h (C99 macros, published through aerial.h); the constexprs here
// are defined from those, and the estimator's defaults come from here.
//
// Preetham et al. 1999 (docs/equations.md §2; the paper's model, the default) and Hosek & Wilkie
// 2012 (docs/equations.md §6). Their turbidities are different quantities (docs/sky_models.md): Γ
// (Eq. 17) is defined through Preetham's T, so a Hosek–Wilkie estimate is converted by
// core/estimate/attenuation_turbidity.hpp before it drives attenuation.
#pragma once

#include "core/common/constants.h"  // the numeric constants: their one definition

namespace aerial {

enum class SkyModel { Preetham = 0, HosekWilkie = 1 };

// the tables' range (Hosek & Wilkie 2012, Sect. 5)
constexpr double kHosekTurbidityMin = AERIAL_HOSEK_TURBIDITY_MIN;
constexpr double kHosekTurbidityMax = AERIAL_HOSEK_TURBIDITY_MAX;
constexpr double kHosekAlbedoMin = 0.0;
constexpr double kHosekAlbedoMax = 1.0;
// grass/soil; Kider's roof site, docs/equations.md §6's fit
constexpr double kDefaultGroundAlbedo = AERIAL_DEFAULT_GROUND_ALBEDO;

// "preetham" or "hosek-wilkie" (the CLI's and the JSON's spelling); nullptr for other values.
const char* sky_model_name(SkyModel model);

// Turbidity domain of a model's fit (Preetham: [kSkyTurbidityMin, kSkyTurbidityMax] of perez.hpp).
double sky_model_turbidity_min(SkyModel model);
double sky_model_turbidity_max(SkyModel model);

// Throws InvalidArgument for an unknown model value, naming `what`.
void check_sky_model(SkyModel model, const char* what = "sky_model");

// Throws OutOfDomain unless albedo ∈ [0, 1] (InvalidArgument when not finite).
void check_ground_albedo(double albedo, const char* what = "ground_albedo");

}  // namespace aerial
