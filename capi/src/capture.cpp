// Camera capture through libcamera.
#include "core/io/capture.hpp"

#include <cstdlib>
#include <cstring>
#include <new>

#include "capi/src/firewall.hpp"

using namespace aerial;
using namespace aerial::capi;

extern "C" {

int32_t aerial_capture_available(void) { return capture_available() ? 1 : 0; }

aerial_status aerial_capture_camera_count(int32_t* count) {
  AERIAL_TRY
  check_not_null(count, "count");
  *count = static_cast<int32_t>(capture_camera_ids().size());
  AERIAL_CATCH
}

aerial_status aerial_capture_camera_id(int32_t index, char* buffer, int32_t capacity) {
  AERIAL_TRY
  const auto ids = capture_camera_ids();
  if (index < 0 || index >= static_cast<int32_t>(ids.size()))
    fail(ErrorKind::NotFound, "index = ", index, ": ", ids.size(), " camera(s) available");
  copy_string(ids[index], buffer, capacity, "buffer");
  AERIAL_CATCH
}

aerial_status aerial_capture_frame(int32_t index, int32_t timeout_ms, aerial_image_view* image) {
  AERIAL_TRY
  check_not_null(image, "image");
  export_owned_image(capture_frame(index, timeout_ms), image);
  AERIAL_CATCH
}

}  // extern "C"
