#include "core/io/jpeg_codec.hpp"

// jpeglib.h needs FILE and size_t declared first.
#include <jerror.h>
#include <jpeglib.h>

#include <csetjmp>
#include <cstddef>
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

// libjpeg's error manager, extended: errors and warnings end the call with a longjmp carrying
// the formatted message; trace messages are dropped. Nothing reaches stderr.
struct ErrorSink {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  int code = 0;
  char message[JMSG_LENGTH_MAX] = {0};
};

[[noreturn]] void on_error(j_common_ptr c) {
  auto* e = reinterpret_cast<ErrorSink*>(c->err);
  e->code = e->mgr.msg_code;
  (*e->mgr.format_message)(c, e->message);
  std::longjmp(e->jump, 1);
}

void on_message(j_common_ptr c, int level) {
  if (level < 0) on_error(c);  // a warning (corrupt data, a premature end) refuses the file
}

void install(ErrorSink* e) {
  jpeg_std_error(&e->mgr);
  e->mgr.error_exit = on_error;
  e->mgr.emit_message = on_message;
}

// Everything the decode writes lives here, outside the function that calls setjmp.
struct JpegRead {
  ErrorSink err;
  bool out_of_memory = false;  // the pixel buffer's allocation failed
  jpeg_decompress_struct cinfo;
  bool created = false;
  std::FILE* file = nullptr;
  std::int64_t max_pixels = 0;
  bool over_limit = false;
  unsigned char* pixels = nullptr;  // malloc, RGB
  unsigned char* cmyk_row = nullptr;
};

bool over(const JpegRead* r) {
  return static_cast<std::int64_t>(r->cinfo.image_width) * r->cinfo.image_height > r->max_pixels;
}

// The steps between libjpeg's setjmp and the end: plain C, no object with a destructor.
bool decode(JpegRead* r) {
  r->cinfo.err = &r->err.mgr;
  install(&r->err);
  if (setjmp(r->err.jump)) {
    // libjpeg refuses a side over 65500 pixels once it has read the frame header: a size over
    // the pixel limit is reported as that.
    if (r->err.code == JERR_IMAGE_TOO_BIG && over(r)) r->over_limit = true;
    return false;
  }
  jpeg_create_decompress(&r->cinfo);
  r->created = true;
  jpeg_stdio_src(&r->cinfo, r->file);
  jpeg_read_header(&r->cinfo, TRUE);
  if (over(r)) {
    r->over_limit = true;  // before anything the size calls for is allocated
    return false;
  }
  count_work(work_counters().image_decodes, 1);
  const bool cmyk = r->cinfo.jpeg_color_space == JCS_CMYK || r->cinfo.jpeg_color_space == JCS_YCCK;
  r->cinfo.out_color_space = cmyk ? JCS_CMYK : JCS_RGB;
  jpeg_start_decompress(&r->cinfo);
  const std::size_t w = r->cinfo.output_width, h = r->cinfo.output_height;
  const std::size_t row = w * 3;
  r->pixels = static_cast<unsigned char*>(std::malloc(row * h == 0 ? 1 : row * h));
  if (cmyk) r->cmyk_row = static_cast<unsigned char*>(std::malloc(w * 4 + 1));
  if (!r->pixels || (cmyk && !r->cmyk_row)) {
    std::snprintf(r->err.message, sizeof r->err.message, "out of memory for %zu bytes of pixels",
                  row * h);
    r->out_of_memory = true;
    return false;
  }
  count_work(work_counters().image_bytes, static_cast<std::int64_t>(row * h));
  while (r->cinfo.output_scanline < r->cinfo.output_height) {
    unsigned char* dst = r->pixels + row * r->cinfo.output_scanline;
    JSAMPROW line = cmyk ? r->cmyk_row : dst;
    jpeg_read_scanlines(&r->cinfo, &line, 1);
    if (!cmyk) continue;
    // Adobe CMYK (stored inverted): each of C, M, Y scaled by K, as OpenCV converts it.
    for (std::size_t x = 0; x < w; ++x) {
      const unsigned char* p = r->cmyk_row + 4 * x;
      const int k = p[3];
      for (int c = 0; c < 3; ++c)
        dst[3 * x + c] = static_cast<unsigned char>(k - (((255 - p[c]) * k) >> 8));
    }
  }
  jpeg_finish_decompress(&r->cinfo);  // reads on to EOI: a file cut after the last row
  return true;
}

struct JpegWrite {
  ErrorSink err;
  jpeg_compress_struct cinfo;
  bool created = false;
  unsigned char* out = nullptr;  // malloc (jpeg_mem_dest)
  unsigned long size = 0;
};

bool encode(JpegWrite* wr, const unsigned char* pixels, int width, int height, int channels,
            bool bgr, int quality) {
  wr->cinfo.err = &wr->err.mgr;
  install(&wr->err);
  if (setjmp(wr->err.jump)) return false;
  jpeg_create_compress(&wr->cinfo);
  wr->created = true;
  jpeg_mem_dest(&wr->cinfo, &wr->out, &wr->size);
  wr->cinfo.image_width = static_cast<JDIMENSION>(width);
  wr->cinfo.image_height = static_cast<JDIMENSION>(height);
  wr->cinfo.input_components = channels;
  wr->cinfo.in_color_space = channels == 1   ? JCS_GRAYSCALE
                             : channels == 4 ? JCS_EXT_RGBA
                             : bgr           ? JCS_EXT_BGR
                                             : JCS_RGB;
  jpeg_set_defaults(&wr->cinfo);
  jpeg_set_quality(&wr->cinfo, quality, TRUE);
  jpeg_start_compress(&wr->cinfo, TRUE);
  const std::size_t row = static_cast<std::size_t>(width) * channels;
  while (wr->cinfo.next_scanline < wr->cinfo.image_height) {
    JSAMPROW line = const_cast<unsigned char*>(pixels) + row * wr->cinfo.next_scanline;
    jpeg_write_scanlines(&wr->cinfo, &line, 1);
  }
  jpeg_finish_compress(&wr->cinfo);
  return true;
}

}  // namespace

OwnedImage decode_jpeg(const std::string& path, std::int64_t max_pixels) {
  JpegRead r{};
  r.max_pixels = max_pixels;
  r.file = open_with_signature(path, "JPEG");
  const bool ok = decode(&r);
  const std::int64_t width = r.cinfo.image_width, height = r.cinfo.image_height;
  if (r.created) jpeg_destroy_decompress(&r.cinfo);
  std::fclose(r.file);
  std::free(r.cmyk_row);
  if (!ok) {
    std::free(r.pixels);
    if (r.over_limit) check_image_pixels(path, width, height, max_pixels);
    if (r.out_of_memory || r.err.code == JERR_OUT_OF_MEMORY)  // ours, or libjpeg's own pools
      fail(ErrorKind::OutOfMemory, "path '", path, "': ", r.err.message);
    if (r.err.code == JWRN_JPEG_EOF)
      fail(ErrorKind::Parse, "path '", path,
           "': truncated JPEG (the file ends before its image data does)");
    fail(ErrorKind::Parse, "path '", path_excerpt(path), "': bad JPEG: ", r.err.message);
  }
  OwnedImage o;
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  o.bytes = MallocBytes::adopt(r.pixels, row * height);
  o.view.data = o.bytes.data();
  o.view.width = static_cast<int>(width);
  o.view.height = static_cast<int>(height);
  o.view.stride_bytes = static_cast<std::int64_t>(row);
  o.view.format = PixelFormat::RGB8;
  o.view.transfer = Transfer::Srgb;
  return o;
}

std::vector<unsigned char> encode_jpeg(const unsigned char* pixels, int width, int height,
                                       int channels, bool bgr, int quality) {
  if (channels != 1 && channels != 3 && channels != 4)
    fail(ErrorKind::InvalidArgument, channels, " channels (JPEG: 1, 3 or 4)");
  if (width < 1 || height < 1 || width > JPEG_MAX_DIMENSION || height > JPEG_MAX_DIMENSION)
    fail(ErrorKind::InvalidArgument, "image ", width, "x", height, ": JPEG sides are 1 to ",
         JPEG_MAX_DIMENSION, " pixels");
  if (quality < 1 || quality > 100)
    fail(ErrorKind::InvalidArgument, "jpeg_quality = ", quality, ": expected 1 to 100");
  JpegWrite wr{};
  const bool ok = encode(&wr, pixels, width, height, channels, bgr, quality);
  if (wr.created) jpeg_destroy_compress(&wr.cinfo);
  std::vector<unsigned char> out;
  if (ok) out.assign(wr.out, wr.out + wr.size);
  std::free(wr.out);
  if (!ok) fail(ErrorKind::Io, "cannot encode JPEG: ", wr.err.message);
  return out;
}

}  // namespace aerial
