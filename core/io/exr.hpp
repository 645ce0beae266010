// OpenEXR reading and writing (linear float images and textures).
//
// Threads: OpenEXR 3.1 compresses and decompresses on ONE process-wide worker pool
// (Imf::globalThreadCount(), 0 by default: everything in the calling thread); each file object
// takes a count of line buffers to keep in flight on that pool (the numThreads argument of
// Imf::InputFile / Imf::OutputFile). A read or write here that is given thread_count N > 1 (0 =
// all cores) passes N to its file and, when the pool is smaller than N, grows the pool to N with
// Imf::setGlobalThreadCount. The pool is never shrunk and never made larger than the largest N
// asked for, so a host that set its own pool keeps at least what it set; a host that wants the
// library to leave the pool alone passes thread_count = 1 (the file then runs in the calling
// thread's pipeline, on whatever pool the host configured).
//
// Uncompressed scanline files are the exception: OpenEXR converts their values one at a time, so
// they are written, and read where the channels read are FLOAT at full resolution, by copying
// whole rows, on thread_count threads of their own (std::thread, not the pool). The files are
// byte for byte those Imf::OutputFile writes.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/io/image_io.hpp"

namespace aerial {

// Extra header attributes (OpenEXR StringAttribute / FloatAttribute / IntAttribute).
struct ExrAttributes {
  std::vector<std::pair<std::string, std::string>> strings;
  std::vector<std::pair<std::string, float>> floats;
  std::vector<std::pair<std::string, int>> ints;
};

// The numThreads argument for an OpenEXR file object given thread_count (0 = all cores, ≥ 1:
// that many), after growing OpenEXR's global pool to it when needed (see above): 0 for one thread.
int exr_file_threads(int thread_count);

// Writes width×height RGBA texels (float, or IEEE half when `half`), rows packed, row 0 = scanline
// 0 (the top, INCREASING_Y line order); `attributes` (optional) go into the header. ZIP
// compression.
void write_exr_rgba(const std::string& path, int width, int height, const void* texels, bool half,
                    const ExrAttributes* attributes = nullptr, int thread_count = 0);

// Writes interleaved float pixels with `channels` ∈ {1 (Y), 3 (RGB), 4 (RGBA)}, straight from the
// caller's rows (row_stride_floats apart), compressed with `compression` on thread_count threads.
void write_exr_float(const std::string& path, int width, int height, int channels,
                     const float* pixels, std::size_t row_stride_floats,
                     ExrCompression compression = ExrCompression::Zip, int thread_count = 0);

// Reads an EXR: R, G, B and A → RGBA32F, R, G, B → RGB32F; otherwise one channel → R32F, chosen
// by name: Z (depth), else Y, else the file's only channel unless it is A. Other channel sets (A
// and a depth named "depth", say) are refused as ambiguous (Parse, naming the channels). Linear,
// rows packed, decoded straight into the returned buffer on thread_count threads (0 = all cores).
// max_pixels bounds the data window (checked on the header before OpenEXR allocates anything;
// image_limits.hpp).
OwnedImage read_exr(const std::string& path, std::int64_t max_pixels, int thread_count = 0);

}  // namespace aerial
