#include "core/io/jpeg_check.hpp"

#include <cstdio>
#include <vector>

#include "core/common/error.hpp"

namespace aerial {
namespace {

bool read_all(const std::string& path, std::vector<unsigned char>* bytes) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  unsigned char buf[65536];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) bytes->insert(bytes->end(), buf, buf + n);
  const bool ok = !std::ferror(f);
  std::fclose(f);
  return ok;
}

}  // namespace

bool looks_like_jpeg(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  unsigned char m[3] = {0, 0, 0};
  const std::size_t n = std::fread(m, 1, 3, f);
  std::fclose(f);
  return n == 3 && m[0] == 0xFF && m[1] == 0xD8 && m[2] == 0xFF;
}

void check_jpeg_complete(const std::string& path) {
  if (!looks_like_jpeg(path)) return;
  std::vector<unsigned char> b;
  if (!read_all(path, &b)) return;
  // The last SOS of the file (an EXIF thumbnail's scan and EOI come before the main image's).
  std::size_t sos = b.size();
  for (std::size_t i = b.size(); i-- > 1;)
    if (b[i - 1] == 0xFF && b[i] == 0xDA) {
      sos = i + 1;
      break;
    }
  if (sos == b.size()) fail(ErrorKind::Parse, "path '", path, "': truncated JPEG (no scan data)");
  // Inside entropy-coded data an FF byte is always followed by 00 or a restart marker, so the
  // first FF D9 after the last SOS is the image's end.
  for (std::size_t i = sos; i + 1 < b.size(); ++i)
    if (b[i] == 0xFF && b[i + 1] == 0xD9) return;
  fail(ErrorKind::Parse, "path '", path,
       "': truncated JPEG (no end-of-image marker after the last scan; ", b.size(),
       " bytes): the decoder would fill the missing rows with grey");
}

}  // namespace aerial
