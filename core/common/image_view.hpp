// Non-owning image view used inside core (capi translates aerial_image_view into this).
#pragma once

#include <cstddef>
#include <cstdint>

namespace aerial {

enum class PixelFormat { RGB8, RGBA8, BGR8, RGB32F, RGBA32F, R32F, R8 };
enum class Transfer { Linear, Srgb };

inline int bytes_per_pixel(PixelFormat f) {
  switch (f) {
    case PixelFormat::RGB8:
    case PixelFormat::BGR8:
      return 3;
    case PixelFormat::RGBA8:
      return 4;
    case PixelFormat::RGB32F:
      return 12;
    case PixelFormat::RGBA32F:
      return 16;
    case PixelFormat::R32F:
      return 4;
    case PixelFormat::R8:
      return 1;
  }
  return 0;
}
inline int channel_count(PixelFormat f) {
  switch (f) {
    case PixelFormat::RGB8:
    case PixelFormat::BGR8:
    case PixelFormat::RGB32F:
      return 3;
    case PixelFormat::RGBA8:
    case PixelFormat::RGBA32F:
      return 4;
    case PixelFormat::R32F:
    case PixelFormat::R8:
      return 1;
  }
  return 0;
}
inline bool is_float(PixelFormat f) {
  return f == PixelFormat::RGB32F || f == PixelFormat::RGBA32F || f == PixelFormat::R32F;
}

struct ImageView {
  void* data = nullptr;
  int width = 0;
  int height = 0;
  std::int64_t stride_bytes = 0;
  PixelFormat format = PixelFormat::RGB8;
  Transfer transfer = Transfer::Srgb;

  template <typename T>
  T* row(int y) const {
    return reinterpret_cast<T*>(static_cast<unsigned char*>(data) + stride_bytes * y);
  }
};

}  // namespace aerial
