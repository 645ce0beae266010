// Frame capture from system cameras through libcamera, in the media component (libaerial_media.so,
// built with libcamera when AERIAL_WITH_LIBCAMERA finds it).
// Without the component or libcamera every call throws ErrorKind::Unsupported naming what is
// missing.
#pragma once

#include <string>
#include <vector>

#include "core/io/image_io.hpp"

namespace aerial {

bool capture_available();                       // built with libcamera
std::vector<std::string> capture_camera_ids();  // empty when the system has none

// One still frame from camera `index` (RGB8 or BGR8, sRGB), waiting at most timeout_ms.
// Throws NotFound (no such camera), Io (the camera failed), Unsupported (not built).
OwnedImage capture_frame(int index, int timeout_ms);

}  // namespace aerial
