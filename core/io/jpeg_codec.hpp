// JPEG decoding and encoding through libjpeg(-turbo).
// Decoding: the file must start with the JPEG signature (SOI, FF D8 FF); its header is read by
// libjpeg (jpeg_read_header) and its size checked against the pixel limit before any pixel is
// allocated. Grey, YCbCr and RGB files decode to 8-bit RGB; CMYK/YCCK (Adobe) ones are converted
// to RGB. libjpeg's errors and its warnings ("Premature end of JPEG file" on a file cut short,
// "Corrupt JPEG data: ..." on damaged entropy-coded data) refuse the file with ErrorKind::Parse
// naming it: the decoder never fills a cut image with grey, and nothing is printed.
// Encoding: baseline JPEG, 4:2:0 chroma, the given quality (1 to 100).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/io/image_io.hpp"

namespace aerial {

OwnedImage decode_jpeg(const std::string& path, std::int64_t max_pixels);

// 8-bit pixels, rows packed (stride = width·channels): 1 = grey, 3 = RGB (B, G, R when bgr),
// 4 = RGBA (alpha is not stored: JPEG has none).
std::vector<unsigned char> encode_jpeg(const unsigned char* pixels, int width, int height,
                                       int channels, bool bgr, int quality);

}  // namespace aerial
