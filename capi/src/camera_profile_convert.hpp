// aerial_camera_profile (C ABI handle) ↔ aerial::CameraProfile (core), shared by the profile,
// estimate and tracker shims.
#pragma once

#include <memory>

#include "aerial/aerial.h"
#include "core/camera/camera_profile.hpp"

struct aerial_camera_profile {
  std::shared_ptr<const aerial::CameraProfile> impl;  // immutable: shared with trackers
};

namespace aerial::capi {

// The core profile of a handle (nullptr for NULL).
inline const CameraProfile* core_profile(const aerial_camera_profile* p) {
  return p ? p->impl.get() : nullptr;
}

}  // namespace aerial::capi
