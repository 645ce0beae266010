// The opaque aerial_context: a thin shell around aerial::Context.
#pragma once

#include "aerial/aerial.h"
#include "core/atmosphere/atmosphere.hpp"
#include "core/context/context.hpp"

struct aerial_context {
  aerial_context(double step_nm, int threads, std::int64_t max_image_pixels)
      : impl(step_nm, threads, max_image_pixels) {}
  aerial::Context impl;
};

namespace aerial::capi {

// Validated translation of the public atmosphere struct (NULL → error naming `name`).
Atmosphere to_core_atmosphere(const aerial_atmosphere* a, const char* name);
const Context& to_core_context(const aerial_context* c, const char* name);

}  // namespace aerial::capi
