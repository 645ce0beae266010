#include "core/io/image_io.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <thread>
#include <vector>

#include "core/common/error.hpp"
#include "core/common/srgb.hpp"
#include "core/common/work_counters.hpp"
#include "core/io/exr.hpp"
#include "core/io/file_write.hpp"
#include "core/io/image_limits.hpp"
#include "core/io/media.hpp"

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

constexpr const char* kNeedsMedia = "PNG/JPEG images need";

// The whole file, read in one call of its size.
std::vector<unsigned char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) fail(ErrorKind::Io, "path '", path, "': cannot open for reading");
  const std::streamoff size = in.tellg();
  if (size < 0) fail(ErrorKind::Io, "path '", path, "': read error");
  std::vector<unsigned char> b(static_cast<std::size_t>(size));
  in.seekg(0);
  if (size > 0 && !in.read(reinterpret_cast<char*>(b.data()), size))
    fail(ErrorKind::Io, "path '", path, "': read error");
  return b;
}

// Frees a buffer the media component returned.
struct MediaBuffer {
  const aerial_media_api* api;
  void* p;
  ~MediaBuffer() {
    if (p) api->release(p);
  }
};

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

namespace {

// The PNG's bytes with only the chunks that shape its pixels: IHDR, PLTE, tRNS, IDAT, IEND.
// Colour-management and text chunks (iCCP, sRGB, gAMA, cHRM, tEXt, ...) do not change what OpenCV
// decodes, but a malformed one makes libpng print "libpng warning: iCCP: ..." straight to stderr,
// between the CLI's own lines. A file that is not a well-formed chunk sequence is
// refused (ErrorKind::Parse) when it ends inside a chunk; a bad signature is left to the decoder.
std::vector<unsigned char> png_pixel_chunks(const std::string& path) {
  std::vector<unsigned char> b = file_bytes(path);
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (b.size() < 8 || std::memcmp(b.data(), sig, 8) != 0) return b;
  std::vector<unsigned char> out(b.begin(), b.begin() + 8);
  std::size_t pos = 8;
  while (pos + 12 <= b.size()) {
    const std::size_t len = (std::size_t{b[pos]} << 24) | (std::size_t{b[pos + 1]} << 16) |
                            (std::size_t{b[pos + 2]} << 8) | std::size_t{b[pos + 3]};
    if (len > b.size() - pos - 12) break;  // a chunk cut short: the file is truncated
    const std::string type(reinterpret_cast<const char*>(&b[pos + 4]), 4);
    const bool keep = type == "IHDR" || type == "PLTE" || type == "tRNS" || type == "IDAT" ||
                      type == "IEND" || !(type[0] & 0x20);  // unknown critical: the decoder's call
    if (keep) out.insert(out.end(), b.begin() + pos, b.begin() + pos + 12 + len);
    pos += 12 + len;
    if (type == "IEND") return out;
  }
  // A file cut inside a chunk: refused here, before libpng prints "libpng error: ..." on stderr.
  if (pos != b.size())
    fail(ErrorKind::Parse, "path '", path,
         "': truncated PNG (the file ends inside a chunk at byte ", pos, ")");
  return out;
}

}  // namespace

OwnedImage load_image(const std::string& path, std::int64_t max_pixels, int thread_count) {
  const std::string e = extension(path);
  if (e == "exr") return read_exr(path, max_pixels, thread_count);  // into the returned buffer
  if (!is_8bit_ext(e))
    fail(ErrorKind::Unsupported, "path '", path, "': unknown image extension '.", e,
         "' (expected .png, .jpg, .jpeg or .exr)");
  {
    std::FILE* fp = std::fopen(path.c_str(), "rb");
    if (!fp) fail(ErrorKind::Io, "path '", path, "': cannot open for reading");
    std::fclose(fp);
  }
  check_png_jpeg_header_pixels(path,
                               max_pixels);  // before the decoder allocates what the header claims
  const aerial_media_api& media = require_media(kNeedsMedia);
  const std::vector<unsigned char> bytes = e == "png" ? png_pixel_chunks(path) : file_bytes(path);
  aerial_media_pixels px{};
  aerial_media_error err{};
  count_work(work_counters().image_decodes, 1);
  if (media.image_decode(bytes.data(), bytes.size(), &px, &err) != 0)
    media_fail(err, "path '" + path + "': ");
  // The module's buffer comes from malloc (media_api.h) and is taken over as it is.
  const PixelFormat pf = px.channels == 4 ? PixelFormat::RGBA8 : PixelFormat::RGB8;
  const std::size_t n = static_cast<std::size_t>(px.width) * px.channels * px.height;
  count_work(work_counters().image_bytes, static_cast<std::int64_t>(n));
  return make_view(MallocBytes::adopt(px.data, n), px.width, px.height, pf, Transfer::Srgb);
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
    fail(ErrorKind::Unsupported, "path '", path, "': unknown image extension '.", e,
         "' (expected .png, .jpg, .jpeg or .exr)");
  const aerial_media_api& media = require_media(kNeedsMedia);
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
  // rename): cv::imwrite reports success for a file a full disk cut to 0 bytes.
  aerial_media_pixels px{const_cast<unsigned char*>(pixels), img.width, img.height, ch,
                         img.format == PixelFormat::BGR8 ? 1 : 0};
  const int threads = options.thread_count > 0
                          ? options.thread_count
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  aerial_media_encode_options eo{sizeof(aerial_media_encode_options), options.png_level,
                                 options.jpeg_quality, threads};
  unsigned char* encoded = nullptr;
  std::size_t size = 0;
  aerial_media_error err{};
  if (media.image_encode(e.c_str(), &px, &eo, &encoded, &size, &err) != 0)
    media_fail(err, "path '" + path + "': ");
  MediaBuffer hold{&media, encoded};
  if (!encoded || size == 0) fail(ErrorKind::Io, "path '", path, "': cannot encode image");
  write_file_replace(path, encoded, size);
}

}  // namespace aerial
