#include "core/io/png_decode.hpp"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/common/bounded_file.hpp"
#include "core/common/error.hpp"
#include "core/common/work_counters.hpp"
#include "core/io/image_limits.hpp"
#include "core/io/image_signature.hpp"

namespace aerial {
namespace {

// Everything the decode writes lives here, outside the function that calls setjmp, so a longjmp
// from libpng loses nothing and skips no destructor.
struct PngRead {
  std::jmp_buf jump;
  std::FILE* file = nullptr;
  std::int64_t offset = 0;  // bytes read so far
  bool truncated = false;
  char message[512] = {0};
  png_structp png = nullptr;
  png_infop info = nullptr;
  std::int64_t max_pixels = 0;
  png_uint_32 width = 0, height = 0;
  bool over_limit = false;
  bool out_of_memory = false;  // an allocation of ours or libpng's structs failed
  int channels = 0;
  unsigned char* pixels = nullptr;  // malloc
  png_bytep* rows = nullptr;        // malloc
};

[[noreturn]] void on_error(png_structp png, png_const_charp msg) {
  auto* r = static_cast<PngRead*>(png_get_error_ptr(png));
  if (!r->message[0]) std::snprintf(r->message, sizeof r->message, "%s", msg);
  std::longjmp(r->jump, 1);
}

// A warning refuses the file too: libpng warns, among others, on an ancillary chunk's bad CRC and
// on image data that does not end where the image does.
[[noreturn]] void on_warning(png_structp png, png_const_charp msg) { on_error(png, msg); }

void read_bytes(png_structp png, png_bytep out, png_size_t n) {
  auto* r = static_cast<PngRead*>(png_get_io_ptr(png));
  const std::size_t got = std::fread(out, 1, n, r->file);
  r->offset += static_cast<std::int64_t>(got);
  if (got != n) {
    r->truncated = !std::ferror(r->file);
    std::snprintf(r->message, sizeof r->message,
                  r->truncated ? "truncated PNG (the file ends at byte %lld, inside a chunk)"
                               : "read error at byte %lld",
                  static_cast<long long>(r->offset));
    png_error(png, r->message);
  }
}

// The steps between libpng's setjmp and the end: plain C, no object with a destructor.
bool decode(PngRead* r) {
  r->png = png_create_read_struct(PNG_LIBPNG_VER_STRING, r, on_error, on_warning);
  if (!r->png) {
    std::snprintf(r->message, sizeof r->message, "libpng: out of memory");
    r->out_of_memory = true;
    return false;
  }
  r->info = png_create_info_struct(r->png);
  if (!r->info) {
    std::snprintf(r->message, sizeof r->message, "libpng: out of memory");
    r->out_of_memory = true;
    return false;
  }
  if (setjmp(r->jump)) return false;
  png_set_read_fn(r->png, r, read_bytes);
  png_set_sig_bytes(r->png, 8);
  // The size limit is ours (the pixel limit, below), not libpng's default of 10^6 per side.
  png_set_user_limits(r->png, PNG_UINT_31_MAX, PNG_UINT_31_MAX);
  // Only the chunks that shape the pixels are parsed: IHDR, PLTE, tRNS, IDAT, IEND.
  static const png_byte kSkipped[] =
      "bKGD\0cHRM\0eXIf\0gAMA\0hIST\0iCCP\0iTXt\0oFFs\0pCAL\0pHYs\0"
      "sBIT\0sCAL\0sPLT\0sRGB\0tEXt\0tIME\0zTXt";
  png_set_keep_unknown_chunks(r->png, PNG_HANDLE_CHUNK_NEVER, nullptr, 0);
  png_set_keep_unknown_chunks(r->png, PNG_HANDLE_CHUNK_NEVER, kSkipped,
                              static_cast<int>(sizeof kSkipped / 5));
  png_read_info(r->png, r->info);
  r->width = png_get_image_width(r->png, r->info);
  r->height = png_get_image_height(r->png, r->info);
  if (static_cast<std::int64_t>(r->width) * r->height > r->max_pixels) {
    r->over_limit = true;  // before anything the size calls for is allocated
    return false;
  }
  count_work(work_counters().image_decodes, 1);
  const int colour = png_get_color_type(r->png, r->info);
  const bool alpha =
      (colour & PNG_COLOR_MASK_ALPHA) || png_get_valid(r->png, r->info, PNG_INFO_tRNS);
  png_set_expand(r->png);  // palette → RGB, grey < 8 bits → 8 bits, tRNS → alpha
  png_set_scale_16(r->png);
  if (!(colour & PNG_COLOR_MASK_COLOR)) png_set_gray_to_rgb(r->png);
  png_set_interlace_handling(r->png);
  png_read_update_info(r->png, r->info);
  r->channels = png_get_channels(r->png, r->info);
  const std::size_t row = static_cast<std::size_t>(r->width) * (alpha ? 4 : 3);
  if (r->channels != (alpha ? 4 : 3) || png_get_rowbytes(r->png, r->info) != row) {
    std::snprintf(r->message, sizeof r->message, "unexpected PNG layout (%d channels)",
                  r->channels);
    return false;
  }
  const std::size_t bytes = row * r->height;
  r->pixels = static_cast<unsigned char*>(std::malloc(bytes == 0 ? 1 : bytes));
  r->rows = static_cast<png_bytep*>(std::malloc(sizeof(png_bytep) * r->height));
  if (!r->pixels || !r->rows) {
    std::snprintf(r->message, sizeof r->message, "out of memory for %zu bytes of pixels", bytes);
    r->out_of_memory = true;
    return false;
  }
  count_work(work_counters().image_bytes, static_cast<std::int64_t>(bytes));
  for (png_uint_32 y = 0; y < r->height; ++y) r->rows[y] = r->pixels + row * y;
  png_read_image(r->png, r->rows);
  png_read_end(r->png, nullptr);  // the last chunks' CRCs, IEND: a file cut after the pixels
  return true;
}

}  // namespace

OwnedImage decode_png(const std::string& path, std::int64_t max_pixels) {
  PngRead r{};
  r.max_pixels = max_pixels;
  r.file = open_with_signature(path, "PNG");
  std::fseek(r.file, 8, SEEK_SET);
  r.offset = 8;
  const bool ok = decode(&r);
  std::fclose(r.file);
  png_destroy_read_struct(r.png ? &r.png : nullptr, r.info ? &r.info : nullptr, nullptr);
  std::free(r.rows);
  if (!ok) {
    std::free(r.pixels);
    if (r.over_limit) check_image_pixels(path, r.width, r.height, max_pixels);
    if (r.out_of_memory)
      fail(ErrorKind::OutOfMemory, "path '", path_excerpt(path), "': ", r.message);
    fail(ErrorKind::Parse, "path '", path_excerpt(path),
         "': ", r.truncated ? "" : "bad PNG: ", r.message);
  }
  OwnedImage o;
  const std::size_t row = static_cast<std::size_t>(r.width) * r.channels;
  o.bytes = MallocBytes::adopt(r.pixels, row * r.height);
  o.view.data = o.bytes.data();
  o.view.width = static_cast<int>(r.width);
  o.view.height = static_cast<int>(r.height);
  o.view.stride_bytes = static_cast<std::int64_t>(row);
  o.view.format = r.channels == 4 ? PixelFormat::RGBA8 : PixelFormat::RGB8;
  o.view.transfer = Transfer::Srgb;
  return o;
}

}  // namespace aerial
