// Camera capture lives in the media component (libaerial_media.so, built with libcamera when
// AERIAL_WITH_LIBCAMERA finds it); the core only forwards to it.
#include "core/io/capture.hpp"

#include <cstring>

#include "core/common/error.hpp"
#include "core/io/media.hpp"

namespace aerial {
namespace {
constexpr const char* kNeedsMedia = "camera capture (libcamera) needs";
}

bool capture_available() {
  const aerial_media_api* m = media_module();
  return m && m->capture_available() != 0;
}

std::vector<std::string> capture_camera_ids() {
  const aerial_media_api& m = require_media(kNeedsMedia);
  aerial_media_error err{};
  int32_t count = 0;
  if (m.capture_camera_count(&count, &err) != 0) media_fail(err, "");
  if (count < 0 || count > kMediaMaxCameras)
    fail(ErrorKind::Io, "camera capture: the media component reports ", count, " cameras (0 to ",
         kMediaMaxCameras, " expected)");
  std::vector<std::string> ids;
  for (int32_t i = 0; i < count; ++i) {
    char buf[512] = {};
    if (m.capture_camera_id(i, buf, sizeof buf, &err) != 0) media_fail(err, "");
    if (!std::memchr(buf, '\0', sizeof buf))
      fail(ErrorKind::Io, "camera capture: the media component's id of camera ", i,
           " is not NUL-terminated within its ", sizeof buf, "-byte buffer");
    ids.emplace_back(buf);
  }
  return ids;
}

OwnedImage capture_frame(int index, int timeout_ms) {
  const aerial_media_api& m = require_media(kNeedsMedia);
  aerial_media_pixels px{};
  aerial_media_error err{};
  if (m.capture_frame(index, timeout_ms, &px, &err) != 0) media_fail(err, "");
  return adopt_media_pixels(m, px, "camera " + std::to_string(index) + ": ");
}

}  // namespace aerial
