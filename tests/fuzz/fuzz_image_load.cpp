// Fuzz target: the image loaders through the C ABI.
// The first input byte picks the extension (0 .png, 1 .jpg, 2 .exr); the rest is written to a file
// and loaded through a context whose pixel limit is 4096, so no input can make a decoder allocate
// more than a 64×64 image: a header that claims more is refused before decoding. Seeds
// (tests/fuzz/make_corpus.py): valid small files, headers claiming 20000², 65536², 100000², and
// an EXR whose data window starts at y = 10^9. Every load must return a status (with a message
// when it fails); on AERIAL_OK the image fits the limit and its layout is the documented one.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "aerial/aerial.h"
#include "tests/capi/owned_image.hpp"

namespace {
constexpr int64_t kLimit = 4096;

[[noreturn]] void die(const char* what, const aerial_image_view& v) {
  std::fprintf(stderr, "fuzz_image_load: %s (%dx%d stride %lld format %d)\n", what, v.width,
               v.height, static_cast<long long>(v.stride_bytes), v.format);
  std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static aerial_context* ctx = [] {
    aerial_context_options o;
    aerial_context_options_defaults(&o);
    o.max_image_pixels = kLimit;
    aerial_context* c = nullptr;
    if (aerial_context_create(&o, &c) != AERIAL_OK) std::abort();
    return c;
  }();
  static const std::string stem = [] {
    const char* tmp = std::getenv("TMPDIR");
    return std::string(tmp && *tmp ? tmp : "/tmp") + "/aerial_fuzz_image_" +
           std::to_string(getpid());
  }();
  if (size == 0) return 0;
  static const char* const ext[] = {".png", ".jpg", ".exr"};
  const std::string path = stem + ext[data[0] % 3];
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  const bool written = std::fwrite(data + 1, 1, size - 1, f) == size - 1;
  if (std::fclose(f) != 0 || !written) return 0;

  TestImage v_owner;
  aerial_image_view& v = v_owner.view;
  const aerial_status s = v_owner.load(ctx, path.c_str());
  std::remove(path.c_str());
  if (s != AERIAL_OK) {
    const char* msg = aerial_last_error();
    if (msg == nullptr || *msg == '\0') die("a failure status without a message", v);
    if (v.data != nullptr) die("a failure status with pixels", v);
    return 0;
  }
  const int32_t bpp = aerial_pixel_format_bytes(v.format);
  if (v.data == nullptr || v.width <= 0 || v.height <= 0 || bpp == 0) die("a bad image", v);
  if (static_cast<int64_t>(v.width) * v.height > kLimit) die("an image above the limit", v);
  if (v.stride_bytes != static_cast<int64_t>(v.width) * bpp) die("rows not packed", v);
  // Touch every byte (ASan: inside the allocation) and check float pixels for the layout only.
  const auto* p = static_cast<const unsigned char*>(v.data);
  unsigned sum = 0;
  for (int64_t i = 0; i < v.stride_bytes * v.height; ++i) sum += p[i];
  (void)sum;
  v_owner.reset();
  return 0;
}
