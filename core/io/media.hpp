// The optional media component (libaerial_media.so: video files, libcamera capture).
// The core never links OpenCV videoio or libcamera; it loads the module on first use, by an
// absolute path only:
//   1. $AERIAL_MEDIA_MODULE when set and not empty: that file only (a path that does not load
//      means "no media component": tests use it to run a build as one without the module); a
//      relative value is taken relative to the working directory at the time libaerial loaded;
//   2. libaerial_media.so in the directory of the library (or program) that holds the core,
//      resolved (realpath) when that library loads, so a later chdir changes nothing.
// Never the working directory, never the loader's search path (LD_LIBRARY_PATH, whose empty
// entries mean the working directory). Before dlopen the file is checked to be a complete ELF
// shared object of libaerial's own class and machine (a truncated or foreign file is refused);
// after it, every field of the module's table (version, size, description, each function).
// A module that loaded is kept for the process; a failed load is tried again on the next use.
#pragma once

#include <string>

#include "core/io/image_io.hpp"
#include "core/io/media_api.h"

namespace aerial {

// The longest description a module may give (bytes, its NUL included).
constexpr std::size_t kMediaDescriptionMax = 1024;
// The largest frame side the module may return (pixels): a bound on its word, not a pixel limit.
constexpr int kMediaMaxSide = 1 << 16;
// The most cameras the module may report.
constexpr int kMediaMaxCameras = 256;

// The module's table, or nullptr when none loads (the reason: media_unavailable_reason()).
const aerial_media_api* media_module();
std::string media_unavailable_reason();

// The absolute directory (ending in '/') the module is looked for in; "" when unknown.
std::string media_library_directory();

// The table, or fail(ErrorKind::Unsupported, ...) naming the component and what failed: `what`
// is the subject and its verb, e.g. "video files need".
const aerial_media_api& require_media(const char* what);

// Throws the module's error (ErrorKind from err.kind), prefixed with `context`.
[[noreturn]] void media_fail(aerial_media_error& err, const std::string& context);

// Takes over a frame the module returned after checking it (pixels present, 3 channels, each side
// 1 to kMediaMaxSide, channel order 0 or 1): an RGB8 or BGR8 sRGB image. A frame that fails a
// check is released through the module and ErrorKind::Io thrown, prefixed with `what`.
OwnedImage adopt_media_pixels(const aerial_media_api& m, aerial_media_pixels& px,
                              const std::string& what);

}  // namespace aerial
