// Image files for the CLI and samples: PNG/JPEG (8-bit sRGB) through the media component, EXR
// (linear float) through OpenEXR, chosen by extension.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <string>

#include "core/common/image_view.hpp"
#include "core/io/image_limits.hpp"

namespace aerial {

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
// allocated; image_limits.hpp).
OwnedImage load_image(const std::string& path, std::int64_t max_pixels);
inline OwnedImage load_image(const std::string& path) {
  return load_image(path, kDefaultMaxImagePixels);
}
// The encoders' settings (aerial_image_save_options; the C ABI validates them). The encoders take
// them as today's fixed settings: EXR ZIP, PNG level 1 and JPEG quality 95 (OpenCV's defaults),
// EXR encoded on the calling thread.
enum class ExrCompression { None, Rle, Zips, Zip, Piz };  // all lossless
struct ImageSaveOptions {
  ExrCompression exr_compression = ExrCompression::Zip;
  int png_level = 1;
  int jpeg_quality = 95;
  int thread_count = 0;  // 0: all cores
};
void save_image(const std::string& path, const ImageView& image,
                const ImageSaveOptions& options = {});

}  // namespace aerial
