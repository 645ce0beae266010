// OpenEXR reading and writing (linear float images and textures).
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

// Writes width×height RGBA texels (float, or IEEE half when `half`), rows packed, row 0 = scanline
// 0 (the top, INCREASING_Y line order); `attributes` (optional) go into the header.
void write_exr_rgba(const std::string& path, int width, int height, const void* texels, bool half,
                    const ExrAttributes* attributes = nullptr);

// Writes interleaved float pixels with `channels` ∈ {1 (Y), 3 (RGB), 4 (RGBA)}.
void write_exr_float(const std::string& path, int width, int height, int channels,
                     const float* pixels, std::size_t row_stride_floats);

// Reads an EXR: RGBA → RGBA32F, RGB → RGB32F, a single channel (Y, Z, R, depth…) → R32F, linear,
// rows packed, decoded straight into the returned buffer. max_pixels bounds the data window
// (checked on the header before OpenEXR allocates anything; image_limits.hpp).
OwnedImage read_exr(const std::string& path, std::int64_t max_pixels);

}  // namespace aerial
