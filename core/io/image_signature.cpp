#include "core/io/image_signature.hpp"

#include <cstring>

#include "core/common/error.hpp"

namespace aerial {

const char* signature_format(const unsigned char* b, std::size_t n) {
  auto starts = [&](const char* magic, std::size_t len, std::size_t at = 0) {
    return n >= at + len && std::memcmp(b + at, magic, len) == 0;
  };
  if (starts("\x89PNG\r\n\x1a\n", 8)) return "PNG";
  if (starts("\xFF\xD8\xFF", 3)) return "JPEG";
  if (starts("\x76\x2F\x31\x01", 4)) return "EXR";
  if (starts("RIFF", 4) && starts("WEBP", 4, 8)) return "WebP";
  if (starts("GIF87a", 6) || starts("GIF89a", 6)) return "GIF";
  if (starts("BM", 2)) return "BMP";
  if (starts("II*\0", 4) || starts("MM\0*", 4)) return "TIFF";
  return "";
}

void fail_signature(const std::string& path, const char* expected, const unsigned char* bytes,
                    std::size_t size) {
  const char* found = signature_format(bytes, size);
  if (*found)
    fail(ErrorKind::Unsupported, "path '", path, "': not a ", expected,
         " file (its signature says ", found,
         "; the format is read from the first bytes, not the name; aerial reads PNG, JPEG and "
         "EXR)");
  fail(ErrorKind::Parse, "path '", path, "': not a ", expected, " file (",
       size == 0 ? "the file is empty" : "its first bytes are not the signature of one", ")");
}

std::FILE* open_with_signature(const std::string& path, const char* expected) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) fail(ErrorKind::Io, "path '", path, "': cannot open for reading");
  unsigned char sig[kSignatureBytes];
  const std::size_t n = std::fread(sig, 1, sizeof sig, f);
  if (std::strcmp(signature_format(sig, n), expected) != 0) {
    std::fclose(f);
    fail_signature(path, expected, sig, n);
  }
  std::rewind(f);
  return f;
}

}  // namespace aerial
