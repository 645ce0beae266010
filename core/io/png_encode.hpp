// PNG encoding (zlib only): the image is cut into horizontal strips (up to kPngMaxStrips, at
// least 64 rows each) that are filtered and deflated on threads, and the strips' deflate streams
// are joined into the file's one zlib stream (every strip but the last ends on a byte boundary with
// a sync flush; the Adler-32 checksums are combined), so a large image encodes in about 1/threads
// of one thread's time and any PNG decoder reads it. Rows use the Sub filter (each byte minus the
// one a pixel to its left): on photographic content it compresses about as well as libpng's per-row
// adaptive choice at a fraction of its cost, and it keeps every row to itself.
//
// Each strip starts with an empty window, so it can be inflated without the strips before it. The
// ancillary chunk aeRS, between IHDR and the first IDAT, says where: per strip, its first row and
// the offset of its first byte in the zlib stream (both 32-bit big-endian; the first strip: row 0,
// offset 2, after the zlib header). png_strips.hpp reads such files on several threads; every other
// decoder skips the chunk (ancillary; private; unsafe to copy, so an editor that changes the image
// data drops it). Files with one strip, or a zlib stream of 4 GiB or more, carry no aeRS.
#pragma once

#include <cstdint>
#include <vector>

namespace aerial {

constexpr int kPngMaxStrips = 32;
constexpr char kPngRestartChunk[5] = "aeRS";

// 8-bit pixels, rows packed (stride = width·channels): 1 = grey, 2 = grey + alpha, 3 = RGB (B, G, R
// when bgr), 4 = RGBA. level: zlib 0 (stored) to 9; threads ≥ 1.
std::vector<unsigned char> encode_png(const unsigned char* pixels, int width, int height,
                                      int channels, bool bgr, int level, int threads);

}  // namespace aerial
