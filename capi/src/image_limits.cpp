// The decoders' pixel limit (core/io/image_limits.hpp), process-wide: the loaders take no context.
#include "core/io/image_limits.hpp"

#include "capi/src/firewall.hpp"

using namespace aerial;
using namespace aerial::capi;

extern "C" {

aerial_status aerial_set_max_image_pixels(int64_t max_pixels) {
  AERIAL_TRY
  set_max_image_pixels(max_pixels);
  AERIAL_CATCH
}

aerial_status aerial_get_max_image_pixels(int64_t* max_pixels) {
  AERIAL_TRY
  check_not_null(max_pixels, "max_pixels");
  *max_pixels = max_image_pixels();
  AERIAL_CATCH
}

}  // extern "C"
