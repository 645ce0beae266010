#include "core/common/image_view_check.hpp"

#include <cstdint>

#include "core/common/error.hpp"

namespace aerial {

void check_image_view(const ImageView& v, const char* name) {
  if (v.data == nullptr) fail(ErrorKind::InvalidArgument, name, "->data is NULL");
  if (v.width <= 0 || v.height <= 0 || v.width > kMaxImageSide || v.height > kMaxImageSide)
    fail(ErrorKind::InvalidArgument, name, " size ", v.width, "x", v.height,
         ": width and height must be in [1, 65536]");
  const int bpp = bytes_per_pixel(v.format);
  if (bpp == 0)
    fail(ErrorKind::InvalidArgument, name, "->format = ", static_cast<int>(v.format),
         ": unknown pixel format");
  const std::int64_t row_bytes = static_cast<std::int64_t>(v.width) * bpp;  // ≤ 2^16 · 16
  if (v.stride_bytes < row_bytes)
    fail(ErrorKind::InvalidArgument, name, "->stride_bytes = ", v.stride_bytes, ": below width × ",
         bpp, " = ", row_bytes);
  // The bytes the view spans, stride × (height − 1) + width × bpp, must not overflow and must not
  // run past the end of the address space (the kernels form pointers data + y × stride).
  const std::uint64_t rows_before_last = static_cast<std::uint64_t>(v.height) - 1;
  const std::uint64_t limit = static_cast<std::uint64_t>(PTRDIFF_MAX) - row_bytes;
  const std::uintptr_t base = reinterpret_cast<std::uintptr_t>(v.data);
  std::uint64_t span = 0;
  const bool overflow = rows_before_last != 0 &&
                        static_cast<std::uint64_t>(v.stride_bytes) > limit / rows_before_last;
  if (!overflow) span = static_cast<std::uint64_t>(v.stride_bytes) * rows_before_last + row_bytes;
  if (overflow || span > UINTPTR_MAX - base)
    fail(ErrorKind::InvalidArgument, name, "->stride_bytes = ", v.stride_bytes,
         ": stride × (height − 1) + width × ", bpp,
         " overflows the address space (height = ", v.height, ")");
  if (is_float(v.format) && (base % alignof(float) != 0 || v.stride_bytes % 4 != 0))
    fail(ErrorKind::InvalidArgument, name, ": float pixels need 4-byte alignment (data = ", v.data,
         ", stride_bytes = ", v.stride_bytes, ")");
}

}  // namespace aerial
