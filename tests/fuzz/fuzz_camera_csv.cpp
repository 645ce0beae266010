// Fuzz target: camera sensitivity CSV parsing (untrusted user files). Any input must either parse
// into a valid sensitivity or throw aerial::Error — never crash, hang, or yield NaN/negative data.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/common/error.hpp"
#include "core/spectral/grid.hpp"
#include "core/spectral/sensitivity.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const aerial::CameraSensitivity s = aerial::parse_sensitivity_csv(text, "fuzz.csv");
    for (const auto& v : s.rgb)
      for (double q : v)
        if (!(q >= 0) || !std::isfinite(q)) std::abort();
    const aerial::CameraResponse r = aerial::make_response(s, aerial::make_grid(5));
    for (const auto& w : r.weight)
      for (double x : w)
        if (!(x >= 0 && x <= 1)) std::abort();
  } catch (const aerial::Error&) {
  }
  return 0;
}
