#include "core/io/image_signature.hpp"

#include <cstring>

#include "core/common/bounded_file.hpp"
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
  if (starts("\0\0\0\x0CjP  \r\n\x87\n", 12) || starts("\xFF\x4F\xFF\x51", 4)) return "JPEG 2000";
  if (starts("8BPS", 4)) return "PSD";
  if (starts("#?RADIANCE", 10) || starts("#?RGBE", 6)) return "Radiance HDR";
  if (starts("qoif", 4)) return "QOI";
  if (starts("\0\0\x01\0", 4)) return "ICO";
  if (n >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '7' &&
      (b[2] == '\n' || b[2] == ' ' || b[2] == '\r' || b[2] == '\t'))
    return "PNM";
  return "";
}

void fail_signature(const std::string& path, const char* expected, const unsigned char* bytes,
                    std::size_t size) {
  const char* found = signature_format(bytes, size);
  if (*found)
    fail(ErrorKind::Unsupported, "path '", path_excerpt(path), "': not a ", expected,
         " file (its signature says ", found,
         "; the format is read from the first bytes, not the name; aerial reads PNG, JPEG and "
         "EXR)");
  fail(ErrorKind::Parse, "path '", path_excerpt(path), "': not a ", expected, " file (",
       size == 0 ? "the file is empty" : "its first bytes are not the signature of one", ")");
}

std::FILE* open_with_signature(const std::string& path, const char* expected) {
  std::FILE* f = open_input_file(path, "path", kMaxImageFileBytes);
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
