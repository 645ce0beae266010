// Image load/save helpers for C callers (the CLI and samples need no other library).
#include "core/io/image_io.hpp"

#include <cstdlib>
#include <cstring>

#include "capi/src/context.hpp"
#include "capi/src/firewall.hpp"
#include "core/io/jpeg_check.hpp"

namespace aerial::capi {

void export_owned_image(OwnedImage&& o, aerial_image_view* image) {
  image->data = o.bytes.release();  // malloc'd: aerial_image_free frees it
  image->width = o.view.width;
  image->height = o.view.height;
  image->stride_bytes = o.view.stride_bytes;
  image->format = static_cast<int32_t>(o.view.format);
  image->transfer =
      o.view.transfer == Transfer::Srgb ? AERIAL_TRANSFER_SRGB : AERIAL_TRANSFER_LINEAR;
}

namespace {

// Both loaders: the file, decoded with `max_pixels` as the pixel limit, handed to the caller.
void load_into(const char* path, std::int64_t max_pixels, aerial_image_view* image) {
  check_not_null(path, "path");
  check_not_null(image, "image");
  check_jpeg_complete(path);  // libjpeg only warns on a truncated file
  export_owned_image(load_image(path, max_pixels), image);
}

}  // namespace

}  // namespace aerial::capi

using namespace aerial;
using namespace aerial::capi;

extern "C" {

aerial_status aerial_image_allocate(int32_t width, int32_t height, int32_t format, int32_t transfer,
                                    aerial_image_view* image) {
  AERIAL_TRY
  check_not_null(image, "image");
  if (width <= 0 || height <= 0 || width > 65536 || height > 65536)
    fail(ErrorKind::InvalidArgument, "size ", width, "x", height,
         ": width and height must be in [1, 65536]");
  const int32_t bpp = aerial_pixel_format_bytes(format);
  if (bpp == 0) fail(ErrorKind::InvalidArgument, "format = ", format, ": unknown pixel format");
  if (transfer != AERIAL_TRANSFER_LINEAR && transfer != AERIAL_TRANSFER_SRGB)
    fail(ErrorKind::InvalidArgument, "transfer = ", transfer, ": expected 0 (linear) or 1 (sRGB)");
  const std::size_t stride = static_cast<std::size_t>(width) * bpp;
  void* data = std::calloc(stride * height, 1);
  if (!data) throw std::bad_alloc();
  image->data = data;
  image->width = width;
  image->height = height;
  image->stride_bytes = static_cast<int64_t>(stride);
  image->format = format;
  image->transfer = transfer;
  AERIAL_CATCH
}

aerial_status aerial_image_load(const char* path, aerial_image_view* image) {
  AERIAL_TRY
  load_into(path, max_image_pixels(), image);
  AERIAL_CATCH
}

aerial_status aerial_context_image_load(const aerial_context* context, const char* path,
                                        aerial_image_view* image) {
  AERIAL_TRY
  load_into(path, to_core_context(context, "context").max_image_pixels(), image);
  AERIAL_CATCH
}

aerial_status aerial_image_save(const char* path, const aerial_image_view* image) {
  AERIAL_TRY
  check_not_null(path, "path");
  save_image(path, to_core_image(image, "image"));
  AERIAL_CATCH
}

aerial_status aerial_image_free(aerial_image_view* image) {
  if (image) {
    std::free(image->data);
    image->data = nullptr;
  }
  return AERIAL_OK;
}

}  // extern "C"
