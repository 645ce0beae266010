#include "core/io/image_limits.hpp"

#include <cstdio>
#include <cstring>
#include <vector>

#include "core/common/bounded_file.hpp"
#include "core/common/error.hpp"

namespace aerial {
namespace {

struct File {
  std::FILE* f;
  explicit File(const std::string& p) : f(std::fopen(p.c_str(), "rb")) {}
  ~File() {
    if (f) std::fclose(f);
  }
  bool read(void* out, std::size_t n) { return f && std::fread(out, 1, n, f) == n; }
  int getc() { return f ? std::fgetc(f) : EOF; }
};

std::uint32_t be32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (p[1] << 16) | (p[2] << 8) | p[3];
}
std::int32_t le32(const unsigned char* p) {
  return static_cast<std::int32_t>(std::uint32_t{p[0]} | (p[1] << 8) | (p[2] << 16) |
                                   (std::uint32_t{p[3]} << 24));
}

}  // namespace

std::int64_t checked_max_image_pixels(std::int64_t max_pixels, const char* name) {
  if (max_pixels < 0 || max_pixels > kMaxImagePixelsLimit)
    fail(ErrorKind::InvalidArgument, name, " = ", max_pixels,
         ": must be in [1, 2^32] (0 = the default ", kDefaultMaxImagePixels, ")");
  return max_pixels == 0 ? kDefaultMaxImagePixels : max_pixels;
}

void check_image_pixels(const std::string& path, std::int64_t width, std::int64_t height,
                        std::int64_t limit) {
  // width, height < 2^32 each in every caller, so the product fits in 64 bits.
  if (width > 0 && height > 0 && width * height > limit)
    fail(ErrorKind::InvalidArgument, "path '", path_excerpt(path), "': the file declares ", width,
         "x", height, " = ", width * height, " pixels, more than the limit of ", limit,
         " (aerial_context_options.max_image_pixels; without a context the default ",
         kDefaultMaxImagePixels, ")");
}

void check_exr_header_pixels(const std::string& path, std::int64_t limit) {
  // Magic, version, then attributes "name\0type\0<int32 size><value>" up to an empty name.
  File f(path);
  unsigned char h[8];
  if (!f.read(h, 8) || be32(h) != 0x762F3101u) return;
  // The version field's flags (byte 5): 0x08 deep data, 0x10 multi-part. aerial reads single-part
  // scanline or tiled images; the other parts' headers, which OpenEXR reads and sizes its tables
  // from, are not checked here, so such files are refused before OpenEXR opens them.
  if (h[5] & 0x18)
    fail(ErrorKind::Unsupported, "path '", path_excerpt(path), "': a ",
         (h[5] & 0x10) ? "multi-part" : "deep", " EXR (aerial reads single-part EXR images)");
  for (int attributes = 0; attributes < 1024; ++attributes) {
    std::string name, type;
    for (std::string* s : {&name, &type}) {
      int c;
      while ((c = f.getc()) != 0) {
        if (c == EOF || s->size() > 255) return;
        s->push_back(static_cast<char>(c));
      }
      if (s == &name && name.empty()) return;  // end of the header without a dataWindow
    }
    unsigned char sz[4];
    if (!f.read(sz, 4)) return;
    const std::int32_t n = le32(sz);
    if (n < 0) return;
    if (name == "dataWindow" && type == "box2i" && n == 16) {
      unsigned char b[16];
      if (!f.read(b, 16)) return;
      const std::int64_t w = static_cast<std::int64_t>(le32(b + 8)) - le32(b) + 1;
      const std::int64_t hgt = static_cast<std::int64_t>(le32(b + 12)) - le32(b + 4) + 1;
      check_image_pixels(path, w, hgt, limit);
      return;
    }
    if (std::fseek(f.f, n, SEEK_CUR) != 0) return;
  }
}

}  // namespace aerial
