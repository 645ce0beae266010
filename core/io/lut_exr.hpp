// An attenuation LUT (core/render/lut.hpp) as an OpenEXR file.
#pragma once

#include <string>

#include "core/render/lut.hpp"

namespace aerial {

// Writes an EXR (R, G, B, A; FLOAT or HALF per format; scanline r = buffer row r) whose header
// carries the descriptor as "aerial.*" attributes (see aerial.h, aerial_lut_write_exr): layout,
// size, ranges, mapping and row order (lut_mapping_string, lut_row_order_string), version.
void write_lut_exr(const LutDesc& d, const void* texels, const std::string& path,
                   const std::string& version = "");

}  // namespace aerial
