// Fuzz target: camera profile JSON (untrusted user files, docs/camera_profile.md). Any input must
// either give a valid profile or throw aerial::Error — never crash, hang, or yield a table that is
// negative, not finite or decreasing, or a geometry the projector refuses.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/camera/camera_profile.hpp"
#include "core/camera/projection.hpp"
#include "core/common/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const aerial::CameraProfile p = aerial::parse_camera_profile(text, "fuzz.json");
    for (const auto& t : p.code_to_linear)
      for (int k = 0; k < 256; ++k) {
        if (!(t[k] >= 0) || !std::isfinite(t[k])) std::abort();
        if (k > 0 && t[k] < t[k - 1]) std::abort();
      }
    if (p.has_geometry) aerial::Projector check(p.geometry);  // throws only on a bug here
  } catch (const aerial::Error&) {
  }
  return 0;
}
