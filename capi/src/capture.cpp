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

aerial_status aerial_capture_camera_count(int64_t* count) {
  AERIAL_TRY
  check_not_null(count, "count");
  *count = static_cast<int64_t>(capture_camera_ids().size());
  AERIAL_CATCH
}

aerial_status aerial_capture_camera_id(int64_t index, char* buffer, int32_t capacity) {
  AERIAL_TRY
  const auto ids = capture_camera_ids();
  if (index < 0 || index >= static_cast<int64_t>(ids.size()))
    fail(ErrorKind::NotFound, "index = ", index, ": ", ids.size(), " camera(s) available");
  copy_string(ids[static_cast<std::size_t>(index)], buffer, capacity, "buffer");
  AERIAL_CATCH
}

aerial_status aerial_capture_frame(int64_t index, int32_t timeout_ms, aerial_image** image) {
  AERIAL_TRY
  check_not_null(image, "image");
  *image = nullptr;
  *image = export_owned_image(capture_frame(to_core_count(index, "index"), timeout_ms));
  AERIAL_CATCH
}

}  // extern "C"
