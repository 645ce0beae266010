// Bounded decoding: every image decoder checks the size a file declares against a pixel
// limit before it allocates anything, so a few-KB file that claims 20000×20000 pixels fails at
// once with InvalidArgument instead of allocating gigabytes.
//
// The limit is a parameter of every loader: a context's (aerial_context_options.max_image_pixels,
// used by aerial_image_load / aerial_video_open), kDefaultMaxImagePixels without a context; there
// is no process-wide setting. Default 2^27 = 134,217,728 pixels: a
// 16384×8192 equirectangular frame fits; the decoded RGBA float image stays ≤ 2 GiB; a 20000×20000
// (4·10^8) claim is refused.
#pragma once

#include <cstdint>
#include <string>

#include "core/common/constants.h"  // the numeric constants: their one definition

namespace aerial {

constexpr std::int64_t kDefaultMaxImagePixels = AERIAL_DEFAULT_MAX_IMAGE_PIXELS;

constexpr std::int64_t kMaxImagePixelsLimit = std::int64_t{1} << 32;

// A limit as given by a caller: 0 means the default; otherwise it must be in [1, 2^32]
// (InvalidArgument naming `name`). Returns the effective limit.
std::int64_t checked_max_image_pixels(std::int64_t max_pixels, const char* name);

// Throws InvalidArgument (naming the path, the declared size and the limit) when w×h exceeds it.
void check_image_pixels(const std::string& path, std::int64_t width, std::int64_t height,
                        std::int64_t max_pixels);

// Read only an EXR file's header (its dataWindow) and check the declared size; a multi-part or deep
// EXR is refused (Unsupported) before OpenEXR reads its other headers. A header that cannot be read
// is left to the decoder (which reports it as a parse error). The PNG and JPEG decoders
// check the size libpng / libjpeg read from the header (png_decode.hpp, jpeg_codec.hpp).
void check_exr_header_pixels(const std::string& path, std::int64_t max_pixels);

}  // namespace aerial
