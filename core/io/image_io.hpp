// Image files for the CLI and samples: PNG/JPEG (8-bit sRGB) through OpenCV, EXR (linear float)
// through OpenEXR, chosen by extension.
#pragma once

#include <string>
#include <vector>

#include "core/common/image_view.hpp"

namespace aerial {

struct OwnedImage {
  std::vector<unsigned char> bytes;
  ImageView view;  // points into bytes
};

OwnedImage load_image(const std::string& path);
void save_image(const std::string& path, const ImageView& image);

}  // namespace aerial
