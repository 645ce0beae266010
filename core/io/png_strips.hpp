// Parallel decoding of the PNG files png_encode writes: their aeRS chunk (png_encode.hpp) marks
// where each strip of rows starts in the zlib stream with an empty window, so the strips are
// inflated (zlib) and unfiltered on several threads.
//
// Only a file of exactly this shape is taken: the PNG signature; IHDR (8-bit RGB or RGBA, not
// interlaced); aeRS; IDAT chunks; IEND; the end of the file; every CRC right. Its strips must
// tile the rows and the zlib stream: each strip but the last inflates to exactly its rows and ends
// on a block boundary at its last byte (zlib's Z_BLOCK state), the last ends the stream just
// before the Adler-32, and the combined Adler-32 matches; every row's filter must be None or Sub
// (the ones that keep a row to itself). Anything else, a file too large for max_pixels included,
// is left to libpng (png_decode.hpp), which then decodes it or says what is wrong with it.
#pragma once

#include <cstdint>
#include <string>

#include "core/io/image_io.hpp"

namespace aerial {

// True with *out decoded (RGB8 or RGBA8, sRGB, rows packed) on `threads` threads (≥ 1), or
// false, with nothing decoded, for a file of any other shape or one that cannot be read (libpng
// then reports it). Throws only std::bad_alloc for the image buffer.
bool decode_png_strips(const std::string& path, std::int64_t max_pixels, int threads,
                       OwnedImage* out);

}  // namespace aerial
