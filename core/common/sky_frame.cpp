#include "core/common/sky_frame.hpp"

#include <cstddef>

#include "core/common/error.hpp"
#include "core/common/srgb.hpp"

namespace aerial {

void check_sky_frame(const ImageView& frame, const char* name) {
  if (frame.data == nullptr) fail(ErrorKind::InvalidArgument, name, ".data is NULL");
  if (frame.width <= 0 || frame.height <= 0)
    fail(ErrorKind::InvalidArgument, name, " size ", frame.width, "x", frame.height,
         ": must be positive");
  if (frame.format == PixelFormat::R32F || frame.format == PixelFormat::R8)
    fail(ErrorKind::InvalidArgument, name,
         ".format: a sky frame must be RGB8, RGBA8, BGR8, RGB32F "
         "or RGBA32F");
}

std::array<double, 3> read_linear_rgb(const ImageView& f, int x, int y) {
  if (is_float(f.format)) {
    const float* p = f.row<float>(y) + static_cast<std::ptrdiff_t>(x) * channel_count(f.format);
    return {p[0], p[1], p[2]};
  }
  int c[3];
  read_codes(f, x, y, c);
  if (f.transfer == Transfer::Srgb) {
    const auto& t = srgb_decode_table();
    return {t[c[0]], t[c[1]], t[c[2]]};
  }
  return {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0};
}

}  // namespace aerial
