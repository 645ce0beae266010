// Images for C callers (the CLI and samples need no other library): the owned aerial_image, load
// and save.
#include "core/io/image_io.hpp"

#include <cstdlib>
#include <cstring>

#include "capi/src/context.hpp"
#include "capi/src/firewall.hpp"

// The opaque owned image: its malloc'd pixels (MallocBytes) and their layout.
struct aerial_image {
  aerial::MallocBytes bytes;
  aerial_image_view view;
};

namespace aerial::capi {

static_assert(AERIAL_EXR_COMPRESSION_NONE == static_cast<int>(ExrCompression::None));
static_assert(AERIAL_EXR_COMPRESSION_RLE == static_cast<int>(ExrCompression::Rle));
static_assert(AERIAL_EXR_COMPRESSION_ZIPS == static_cast<int>(ExrCompression::Zips));
static_assert(AERIAL_EXR_COMPRESSION_ZIP == static_cast<int>(ExrCompression::Zip));
static_assert(AERIAL_EXR_COMPRESSION_PIZ == static_cast<int>(ExrCompression::Piz));

aerial_image* export_owned_image(OwnedImage&& o) {
  auto* image = new aerial_image;
  image->view.width = o.view.width;
  image->view.height = o.view.height;
  image->view.stride_bytes = o.view.stride_bytes;
  image->view.format = static_cast<int32_t>(o.view.format);
  image->view.transfer = o.view.transfer == Transfer::Srgb ? AERIAL_TRANSFER_FUNCTION_SRGB
                                                           : AERIAL_TRANSFER_FUNCTION_LINEAR;
  image->bytes = std::move(o.bytes);
  image->view.data = image->bytes.data();
  return image;
}

namespace {

aerial_image_save_options save_options_defaults() {
  const ImageSaveOptions c;  // core's defaults are the ABI's
  aerial_image_save_options o;
  std::memset(&o, 0, sizeof o);
  o.struct_size = sizeof o;
  o.exr_compression = static_cast<int32_t>(c.exr_compression);
  o.png_level = c.png_level;
  o.jpeg_quality = c.jpeg_quality;
  o.thread_count = c.thread_count;
  return o;
}

ImageSaveOptions to_core_save_options(const aerial_image_save_options* options) {
  aerial_image_save_options o = save_options_defaults();
  if (options) {
    check_struct(options, "options");
    o = read_struct(options, save_options_defaults());
  }
  if (o.exr_compression < AERIAL_EXR_COMPRESSION_NONE ||
      o.exr_compression > AERIAL_EXR_COMPRESSION_PIZ)
    fail(ErrorKind::InvalidArgument, "options->exr_compression = ", o.exr_compression,
         ": expected AERIAL_EXR_COMPRESSION_NONE (0), _RLE (1), _ZIPS (2), _ZIP (3) or _PIZ (4)");
  if (o.png_level < 0 || o.png_level > 9)
    fail(ErrorKind::InvalidArgument, "options->png_level = ", o.png_level, ": must be in [0, 9]");
  if (o.jpeg_quality < 1 || o.jpeg_quality > 100)
    fail(ErrorKind::InvalidArgument, "options->jpeg_quality = ", o.jpeg_quality,
         ": must be in [1, 100]");
  if (o.thread_count < 0 || o.thread_count > 1024)
    fail(ErrorKind::InvalidArgument, "options->thread_count = ", o.thread_count,
         ": must be in [0, 1024] (0 = all cores)");
  ImageSaveOptions c;
  c.exr_compression = static_cast<ExrCompression>(o.exr_compression);
  c.png_level = o.png_level;
  c.jpeg_quality = o.jpeg_quality;
  c.thread_count = o.thread_count;
  return c;
}

}  // namespace

}  // namespace aerial::capi

using namespace aerial;
using namespace aerial::capi;

extern "C" {

aerial_status aerial_image_create(int32_t width, int32_t height, int32_t format, int32_t transfer,
                                  aerial_image** image) {
  AERIAL_TRY
  check_not_null(image, "image");
  *image = nullptr;
  if (width <= 0 || height <= 0 || width > 65536 || height > 65536)
    fail(ErrorKind::InvalidArgument, "size ", width, "x", height,
         ": width and height must be in [1, 65536]");
  if (aerial_pixel_format_bytes(format) == 0)
    fail(ErrorKind::InvalidArgument, "format = ", format, ": unknown pixel format");
  if (transfer != AERIAL_TRANSFER_FUNCTION_LINEAR && transfer != AERIAL_TRANSFER_FUNCTION_SRGB)
    fail(ErrorKind::InvalidArgument, "transfer = ", transfer, ": expected 0 (linear) or 1 (sRGB)");
  *image = export_owned_image(make_owned_image(
      width, height, static_cast<PixelFormat>(format),
      transfer == AERIAL_TRANSFER_FUNCTION_SRGB ? Transfer::Srgb : Transfer::Linear));
  AERIAL_CATCH
}

aerial_status aerial_image_load(const aerial_context* context, const char* path,
                                aerial_image** image) {
  AERIAL_TRY
  check_not_null(image, "image");
  *image = nullptr;
  check_not_null(path, "path");
  // The context's pixel limit and its threads (EXR decoding); NULL: the default limit, all cores.
  std::int64_t max_pixels = kDefaultMaxImagePixels;
  int threads = 0;
  if (context) {
    const ContextUse use(context, "context");
    max_pixels = use->max_image_pixels();
    threads = use->thread_count();
  }
  *image = export_owned_image(load_image(path, max_pixels, threads));
  AERIAL_CATCH
}

aerial_status aerial_image_borrow(const aerial_image* image, aerial_image_view* view) {
  AERIAL_TRY
  check_not_null(image, "image");
  check_not_null(view, "view");
  *view = image->view;
  AERIAL_CATCH
}

aerial_status aerial_image_destroy(aerial_image* image) {
  delete image;
  return AERIAL_OK;
}

aerial_status aerial_image_save_options_defaults(aerial_image_save_options* options) {
  AERIAL_TRY
  check_not_null(options, "options");
  *options = save_options_defaults();
  AERIAL_CATCH
}

aerial_status aerial_image_save(const char* path, const aerial_image_view* image,
                                const aerial_image_save_options* options) {
  AERIAL_TRY
  check_not_null(path, "path");
  const ImageView view = to_core_image(image, "image");
  save_image(path, view, to_core_save_options(options));
  AERIAL_CATCH
}

}  // extern "C"
