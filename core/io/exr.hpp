// OpenEXR reading and writing (linear float images and textures).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace aerial {

// Extra header attributes (OpenEXR StringAttribute / FloatAttribute / IntAttribute).
struct ExrAttributes {
  std::vector<std::pair<std::string, std::string>> strings;
  std::vector<std::pair<std::string, float>> floats;
  std::vector<std::pair<std::string, int>> ints;
};

// Writes width×height RGBA texels (float, or IEEE half when `half`), rows packed, row 0 = scanline 0
// (the top, INCREASING_Y line order); `attributes` (optional) go into the header.
void write_exr_rgba(const std::string& path, int width, int height, const void* texels, bool half,
                    const ExrAttributes* attributes = nullptr);

// Writes interleaved float pixels with `channels` ∈ {1 (Y), 3 (RGB), 4 (RGBA)}.
void write_exr_float(const std::string& path, int width, int height, int channels,
                     const float* pixels, std::size_t row_stride_floats);

struct FloatImage {
  int width = 0, height = 0, channels = 0;  // 1, 3 or 4
  std::vector<float> pixels;                // interleaved, rows packed
};

// Reads an EXR: RGBA → 4 channels, RGB → 3, a single channel (Y, Z, R, depth…) → 1.
FloatImage read_exr(const std::string& path);

}  // namespace aerial
