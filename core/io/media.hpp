// The optional media component (libaerial_media.so: video files, libcamera capture).
// The core never links OpenCV videoio or libcamera; it loads the module on first use:
//   1. $AERIAL_MEDIA_MODULE when set and not empty: that file only (a path that does not load
//      means "no media component": tests use it to run a build as one without the module);
//   2. libaerial_media.so in the directory of the library (or program) that holds the core;
//   3. libaerial_media.so on the default dynamic-loader search path.
#pragma once

#include <string>

#include "core/io/media_api.h"

namespace aerial {

// The module's table, or nullptr when none loads (the reason: media_unavailable_reason()).
const aerial_media_api* media_module();
std::string media_unavailable_reason();

// The table, or fail(ErrorKind::Unsupported, ...) naming the component: `what` is the subject and
// its verb, e.g. "video files need".
const aerial_media_api& require_media(const char* what);

// Throws the module's error (ErrorKind from err.kind), prefixed with `context`.
[[noreturn]] void media_fail(const aerial_media_error& err, const std::string& context);

}  // namespace aerial
