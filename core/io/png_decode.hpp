// PNG decoding through libpng. The file must start with the PNG signature; its header (IHDR) is
// read by libpng and its size checked against the pixel limit before any pixel is allocated.
// Palette, grey, 1/2/4-bit and 16-bit files are converted to 8-bit RGB, or RGBA when the file has
// alpha (an alpha channel or a tRNS chunk); 16-bit samples are scaled (v·255/65535, rounded).
// Ancillary chunks that do not shape the pixels (iCCP, sRGB, gAMA, cHRM, text, ...) are skipped
// unparsed, their CRC still checked. libpng's errors and warnings (a bad CRC, a file cut short,
// data after the image) all refuse the file with ErrorKind::Parse naming it: nothing is printed.
#pragma once

#include <cstdint>
#include <string>

#include "core/io/image_io.hpp"

namespace aerial {

OwnedImage decode_png(const std::string& path, std::int64_t max_pixels);

}  // namespace aerial
