// Argument checks shared by core entry points. Each names the argument in its message.
#pragma once

#include <cmath>

#include "core/common/error.hpp"

namespace aerial {

inline void require_finite(double value, const char* name) {
  if (!std::isfinite(value))
    fail(ErrorKind::InvalidArgument, name, " = ", value, ": must be finite");
}

inline void require_range(double value, double lo, double hi, const char* name) {
  require_finite(value, name);
  if (value < lo || value > hi)
    fail(ErrorKind::OutOfDomain, name, " = ", value, ": must be in [", lo, ", ", hi, "]");
}

inline void require_positive(double value, const char* name) {
  require_finite(value, name);
  if (!(value > 0)) fail(ErrorKind::InvalidArgument, name, " = ", value, ": must be > 0");
}

}  // namespace aerial
