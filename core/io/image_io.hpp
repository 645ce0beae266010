// Image files for the CLI and samples: PNG (libpng to read, png_encode.hpp to write) and JPEG
// (libjpeg) as 8-bit sRGB, EXR (linear float) through OpenEXR, chosen by extension. A file whose
// first bytes are not its extension's format is refused (image_signature.hpp).
#pragma once

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <string>

#include "core/common/image_view.hpp"
#include "core/io/image_limits.hpp"

namespace aerial {

// Asks the kernel to back a large block (an image's pixels, an encoded file) with huge pages where
// it can (Linux madvise MADV_HUGEPAGE; elsewhere nothing): the first touch of a 4K frame's buffer
// then faults a few hundred times instead of tens of thousands. Blocks under 4 MiB are left alone.
inline void advise_huge_pages(void* p, std::size_t n) {
#ifdef MADV_HUGEPAGE
  constexpr std::size_t kLarge = std::size_t{4} << 20;
  const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  if (n < kLarge || page == 0) return;
  // the whole pages inside the block; a refusal (no THP in this kernel) changes nothing
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(p) + page - 1) / page * page;
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(p) + n) / page * page;
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)p;
  (void)n;
#endif
}

// Pixels in one malloc'd block, so that the C ABI can hand them to its caller as they are (freed
// with free() by aerial_image_destroy): a decoder writes into the buffer it returns, with no copy
// between the decoder and the caller.
class MallocBytes {
 public:
  MallocBytes() = default;
  // n zeroed bytes (std::bad_alloc when calloc fails).
  static MallocBytes zeroed(std::size_t n) {
    void* p = std::calloc(n == 0 ? 1 : n, 1);
    if (!p) throw std::bad_alloc();
    advise_huge_pages(p, n);
    return adopt(p, n);
  }
  // Takes over p (from malloc) holding n bytes.
  static MallocBytes adopt(void* p, std::size_t n) {
    MallocBytes b;
    b.p_.reset(static_cast<unsigned char*>(p));
    b.n_ = n;
    return b;
  }

  unsigned char* data() const { return p_.get(); }
  std::size_t size() const { return n_; }
  unsigned char* release() {
    n_ = 0;
    return p_.release();
  }

 private:
  struct Free {
    void operator()(unsigned char* p) const { std::free(p); }
  };
  std::unique_ptr<unsigned char, Free> p_;
  std::size_t n_ = 0;
};

struct OwnedImage {
  MallocBytes bytes;
  ImageView view;  // points into bytes
};

// A zeroed image, rows packed.
OwnedImage make_owned_image(int width, int height, PixelFormat format, Transfer transfer);

// Loads by extension. max_pixels bounds the size the file declares (checked before anything is
// allocated; image_limits.hpp); thread_count: the decode threads of an EXR (0 = all cores; exr.hpp
// says how OpenEXR's pool is used) and of a PNG that png_encode wrote (png_strips.hpp).
OwnedImage load_image(const std::string& path, std::int64_t max_pixels, int thread_count = 0);
inline OwnedImage load_image(const std::string& path) {
  return load_image(path, kDefaultMaxImagePixels);
}

// OpenEXR's lossless compressions (the values of aerial_exr_compression).
enum class ExrCompression : int { None = 0, Rle = 1, Zips = 2, Zip = 3, Piz = 4 };

// The zlib level PNGs are written with unless the caller picks one: 1, the fastest that
// compresses, which png_encode runs with zlib's Z_RLE strategy (matches one pixel back only). On
// photographic content, Sub-filtered, the residuals repeat in runs and little else: its files are
// as small as level 6's or smaller, for a fraction of the encode time; levels 2 to 9 (zlib's
// default strategy) cost more for no gain there. Level 0 stores the filtered rows (files about 5
// times larger). bench/cli_wall.py --png-levels measures them.
constexpr int kDefaultPngLevel = 1;
constexpr int kDefaultJpegQuality = 95;

struct ImageSaveOptions {
  ExrCompression exr_compression = ExrCompression::Zip;
  int png_level = kDefaultPngLevel;        // zlib level, 0 to 9
  int jpeg_quality = kDefaultJpegQuality;  // 1 to 100
  int thread_count = 0;                    // EXR and PNG encode threads; 0 = all cores
};

// Checks the options (ErrorKind::InvalidArgument naming the field and its value).
void check_image_save_options(const ImageSaveOptions& options);

// Saves by extension: EXR (float written as it is, 8-bit decoded to linear float) with
// options.exr_compression on options.thread_count threads; PNG/JPEG (8-bit as it is, float
// encoded to 8-bit sRGB) with options.png_level (PNG in strips on options.thread_count threads) /
// options.jpeg_quality. The file is replaced only
// once it is complete and on disk (file_write.hpp).
void save_image(const std::string& path, const ImageView& image,
                const ImageSaveOptions& options = ImageSaveOptions{});

}  // namespace aerial
