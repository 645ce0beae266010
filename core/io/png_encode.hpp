// PNG encoding (zlib only): the image is cut into horizontal strips that are filtered
// and deflated on their own threads, and the strips' deflate streams are joined into the file's
// one zlib stream (every strip but the last ends on a byte boundary with a sync flush; the Adler-32
// checksums are combined), so a large image encodes in about 1/threads of one thread's time and
// any PNG decoder reads it. Rows use the Sub filter (each byte minus the one a pixel to its left):
// on photographic content it compresses about as well as libpng's per-row adaptive choice at a
// fraction of its cost.
#pragma once

#include <cstdint>
#include <vector>

namespace aerial {

// 8-bit pixels, rows packed (stride = width·channels): 1 = grey, 2 = grey + alpha, 3 = RGB (B, G, R
// when bgr), 4 = RGBA. level: zlib 0 (stored) to 9; threads ≥ 1.
std::vector<unsigned char> encode_png(const unsigned char* pixels, int width, int height,
                                      int channels, bool bgr, int level, int threads);

}  // namespace aerial
