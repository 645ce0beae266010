// aerial_projection (C ABI) → aerial::Projection (core), shared by the projection, sun, estimate
// and sky-render shims.
#pragma once

#include "aerial/aerial.h"
#include "capi/src/firewall.hpp"
#include "core/camera/projection.hpp"

namespace aerial::capi {

aerial_projection projection_defaults();

// Checks struct_size and every field (InvalidArgument naming it), returns the core projection.
Projection to_core_projection(const aerial_projection* p, const char* name);

// The public struct of a core projection (full size).
aerial_projection from_core_projection(const Projection& p);

}  // namespace aerial::capi
