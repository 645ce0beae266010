#include "core/io/image_io.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <thread>
#include <vector>

#include "core/common/bounded_file.hpp"
#include "core/common/error.hpp"
#include "core/common/srgb.hpp"
#include "core/io/exr.hpp"
#include "core/io/file_write.hpp"
#include "core/io/jpeg_codec.hpp"
#include "core/io/png_decode.hpp"
#include "core/io/png_encode.hpp"
#include "core/io/png_strips.hpp"

namespace aerial {
namespace {

std::string extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string e = path.substr(dot + 1);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

bool is_8bit_ext(const std::string& e) { return e == "png" || e == "jpg" || e == "jpeg"; }

int worker_threads(int thread_count) {
  return thread_count > 0 ? thread_count
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

OwnedImage make_view(MallocBytes bytes, int w, int h, PixelFormat f, Transfer t) {
  OwnedImage o;
  const std::size_t stride = static_cast<std::size_t>(w) * bytes_per_pixel(f);
  o.bytes = std::move(bytes);
  o.view.data = o.bytes.data();
  o.view.width = w;
  o.view.height = h;
  o.view.stride_bytes = static_cast<std::int64_t>(stride);
  o.view.format = f;
  o.view.transfer = t;
  return o;
}

}  // namespace

OwnedImage make_owned_image(int w, int h, PixelFormat f, Transfer t) {
  const std::size_t bytes = static_cast<std::size_t>(w) * bytes_per_pixel(f) * h;
  return make_view(MallocBytes::zeroed(bytes), w, h, f, t);
}

OwnedImage load_image(const std::string& path, std::int64_t max_pixels, int thread_count) {
  const std::string e = extension(path);
  if (e == "exr") return read_exr(path, max_pixels, thread_count);  // into the returned buffer
  if (!is_8bit_ext(e))
    fail(ErrorKind::Unsupported, "path '", path_excerpt(path), "': unknown image extension '.",
         excerpt(e), "' (expected .png, .jpg, .jpeg or .exr)");
  // The decoders check the size the header declares before they allocate (image_limits.hpp).
  if (e == "png") {
    OwnedImage img;  // the strips of our own files on threads (png_strips.hpp), else libpng
    if (decode_png_strips(path, max_pixels, worker_threads(thread_count), &img)) return img;
    return decode_png(path, max_pixels);
  }
  return decode_jpeg(path, max_pixels);
}

void check_image_save_options(const ImageSaveOptions& o) {
  const int c = static_cast<int>(o.exr_compression);
  if (c < static_cast<int>(ExrCompression::None) || c > static_cast<int>(ExrCompression::Piz))
    fail(ErrorKind::InvalidArgument, "exr_compression = ", c,
         ": expected 0 (none), 1 (rle), 2 (zips), 3 (zip) or 4 (piz)");
  if (o.png_level < 0 || o.png_level > 9)
    fail(ErrorKind::InvalidArgument, "png_level = ", o.png_level, ": expected a zlib level 0 to 9");
  if (o.jpeg_quality < 1 || o.jpeg_quality > 100)
    fail(ErrorKind::InvalidArgument, "jpeg_quality = ", o.jpeg_quality, ": expected 1 to 100");
  if (o.thread_count < 0)
    fail(ErrorKind::InvalidArgument, "thread_count = ", o.thread_count,
         ": expected 0 (all cores) or more");
}

void save_image(const std::string& path, const ImageView& img, const ImageSaveOptions& options) {
  check_image_save_options(options);
  const std::string e = extension(path);
  const int ch = channel_count(img.format);
  const std::size_t row_values = static_cast<std::size_t>(img.width) * ch;
  if (e == "exr") {
    if (is_float(img.format)) {  // written from the caller's rows, no copy
      write_exr_float(path, img.width, img.height, ch, &img.row<const float>(0)[0],
                      static_cast<std::size_t>(img.stride_bytes) / sizeof(float),
                      options.exr_compression, options.thread_count);
      return;
    }
    std::vector<float> px(row_values * img.height);
    const auto& dec = srgb_decode_table();
    const bool srgb = img.transfer == Transfer::Srgb && img.format != PixelFormat::R8;
    for (int y = 0; y < img.height; ++y) {
      const unsigned char* src = img.row<const unsigned char>(y);
      float* dst = px.data() + static_cast<std::size_t>(y) * row_values;
      for (int x = 0; x < img.width; ++x)
        for (int c = 0; c < ch; ++c) {
          const int src_c = img.format == PixelFormat::BGR8 ? 2 - c : c;
          const unsigned char b = src[x * ch + src_c];
          dst[x * ch + c] = srgb && c != 3 ? dec[b] : b / 255.0f;
        }
    }
    write_exr_float(path, img.width, img.height, ch, px.data(), row_values, options.exr_compression,
                    options.thread_count);
    return;
  }
  if (!is_8bit_ext(e))
    fail(ErrorKind::Unsupported, "path '", path_excerpt(path), "': unknown image extension '.",
         excerpt(e), "' (expected .png, .jpg, .jpeg or .exr)");
  // 8-bit rows that are packed go to the encoder as they are; float ones are encoded to 8 bits.
  std::vector<unsigned char> converted;
  const unsigned char* pixels = img.row<const unsigned char>(0);
  const bool packed = static_cast<std::size_t>(img.stride_bytes) == row_values;
  if (is_float(img.format) || !packed) {
    converted.resize(row_values * img.height);
    for (int y = 0; y < img.height; ++y) {
      unsigned char* dst = converted.data() + static_cast<std::size_t>(y) * row_values;
      if (!is_float(img.format)) {
        std::memcpy(dst, img.row<const unsigned char>(y), row_values);
        continue;
      }
      const float* src = img.row<const float>(y);
      for (std::size_t i = 0; i < row_values; ++i) {
        const bool linear_colour = !(i % ch == 3 || img.transfer == Transfer::Srgb);
        dst[i] = linear_colour
                     ? srgb_encode_u8(src[i])
                     : static_cast<unsigned char>(std::clamp(src[i], 0.0f, 1.0f) * 255.0f + 0.5f);
      }
    }
    pixels = converted.data();
  }
  // Encoded in memory, then written by write_file_replace (temporary file, checked writes, fsync,
  // rename): a full disk cannot leave a file cut short behind a reported success.
  const bool bgr = img.format == PixelFormat::BGR8;
  std::vector<unsigned char> encoded;
  if (e == "png") {
    encoded = encode_png(pixels, img.width, img.height, ch, bgr, options.png_level,
                         worker_threads(options.thread_count));
  } else {
    encoded = encode_jpeg(pixels, img.width, img.height, ch, bgr, options.jpeg_quality);
  }
  write_file_replace(path, encoded.data(), encoded.size());
}

}  // namespace aerial
