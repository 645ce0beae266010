// Reading a sky frame's pixels (any colour format of image_view.hpp), shared by the sky sampler,
// the airlight and the tracker (core/estimate/) and sun detection (core/sun/).
#pragma once

#include <array>
#include <cstddef>

#include "core/common/image_view.hpp"

namespace aerial {

// Throws InvalidArgument unless frame is an RGB(A)/BGR colour view with data.
void check_sky_frame(const ImageView& frame, const char* name);

// 8-bit channel codes of a pixel in R, G, B order (8-bit formats only). No checks.
inline void read_codes(const ImageView& f, int x, int y, int c[3]) {
  const unsigned char* p =
      f.row<unsigned char>(y) + static_cast<std::ptrdiff_t>(x) * bytes_per_pixel(f.format);
  if (f.format == PixelFormat::BGR8) {
    c[0] = p[2], c[1] = p[1], c[2] = p[0];
  } else {
    c[0] = p[0], c[1] = p[1], c[2] = p[2];
  }
}

// Linear RGB of one pixel (8-bit sRGB decoded, BGR reordered). No checks: the caller validated.
std::array<double, 3> read_linear_rgb(const ImageView& frame, int x, int y);

}  // namespace aerial
