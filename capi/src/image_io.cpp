// Image load/save helpers for C callers (the CLI and samples need no other library).
#include "core/io/image_io.hpp"

#include <cstdlib>
#include <cstring>

#include "capi/src/context.hpp"
#include "capi/src/firewall.hpp"
#include "core/io/jpeg_check.hpp"

static_assert(AERIAL_EXR_COMPRESSION_NONE == static_cast<int>(aerial::ExrCompression::None));
static_assert(AERIAL_EXR_COMPRESSION_RLE == static_cast<int>(aerial::ExrCompression::Rle));
static_assert(AERIAL_EXR_COMPRESSION_ZIPS == static_cast<int>(aerial::ExrCompression::Zips));
static_assert(AERIAL_EXR_COMPRESSION_ZIP == static_cast<int>(aerial::ExrCompression::Zip));
static_assert(AERIAL_EXR_COMPRESSION_PIZ == static_cast<int>(aerial::ExrCompression::Piz));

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

// Both loaders: the file, decoded with `max_pixels` as the pixel limit on `threads` threads (EXR;
// 0 = all cores), handed to the caller.
void load_into(const char* path, std::int64_t max_pixels, int threads, aerial_image_view* image) {
  check_not_null(path, "path");
  check_not_null(image, "image");
  check_jpeg_complete(path);  // libjpeg only warns on a truncated file
  export_owned_image(load_image(path, max_pixels, threads), image);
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
  load_into(path, max_image_pixels(), 0, image);
  AERIAL_CATCH
}

aerial_status aerial_context_image_load(const aerial_context* context, const char* path,
                                        aerial_image_view* image) {
  AERIAL_TRY
  const Context& c = to_core_context(context, "context");
  load_into(path, c.max_image_pixels(), c.thread_count(), image);
  AERIAL_CATCH
}

aerial_status aerial_exr_compression_from_name(const char* name, int32_t* compression) {
  AERIAL_TRY
  check_not_null(name, "name");
  check_not_null(compression, "compression");
  for (int32_t c = AERIAL_EXR_COMPRESSION_NONE; c <= AERIAL_EXR_COMPRESSION_PIZ; ++c)
    if (std::strcmp(name, aerial_exr_compression_name(c)) == 0) {
      *compression = c;
      return AERIAL_OK;
    }
  fail(ErrorKind::NotFound, "compression '", name, "': expected none, rle, zips, zip or piz");
  AERIAL_CATCH
}

const char* aerial_exr_compression_name(int32_t compression) {
  switch (compression) {
    case AERIAL_EXR_COMPRESSION_NONE:
      return "none";
    case AERIAL_EXR_COMPRESSION_RLE:
      return "rle";
    case AERIAL_EXR_COMPRESSION_ZIPS:
      return "zips";
    case AERIAL_EXR_COMPRESSION_ZIP:
      return "zip";
    case AERIAL_EXR_COMPRESSION_PIZ:
      return "piz";
    default:
      return nullptr;
  }
}

aerial_status aerial_image_save_options_defaults(aerial_image_save_options* options) {
  AERIAL_TRY
  check_not_null(options, "options");
  const ImageSaveOptions d;
  options->struct_size = sizeof(aerial_image_save_options);
  options->exr_compression = static_cast<int32_t>(d.exr_compression);
  options->png_level = d.png_level;
  options->jpeg_quality = d.jpeg_quality;
  options->thread_count = d.thread_count;
  AERIAL_CATCH
}

aerial_status aerial_image_save(const char* path, const aerial_image_view* image,
                                const aerial_image_save_options* options) {
  AERIAL_TRY
  check_not_null(path, "path");
  ImageSaveOptions o;
  if (options) {
    check_struct(options, "options");
    aerial_image_save_options defaults;
    aerial_image_save_options_defaults(&defaults);
    const aerial_image_save_options in = read_struct(options, defaults);
    o.exr_compression = static_cast<ExrCompression>(in.exr_compression);
    o.png_level = in.png_level;
    o.jpeg_quality = in.jpeg_quality;
    o.thread_count = in.thread_count;
    try {
      check_image_save_options(o);
    } catch (const Error& e) {
      fail(e.kind(), "options->", e.what());
    }
  }
  save_image(path, to_core_image(image, "image"), o);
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
