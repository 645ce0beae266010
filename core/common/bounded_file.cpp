#include "core/common/bounded_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "core/common/error.hpp"

namespace aerial {
namespace {

bool utf8_continuation(unsigned char c) { return (c & 0xC0) == 0x80; }

const char* file_type(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

}  // namespace

std::string excerpt(const std::string& s, std::size_t max_chars) {
  if (s.size() <= max_chars) return s;
  std::size_t head = max_chars - max_chars / 4;
  while (head > 0 && utf8_continuation(static_cast<unsigned char>(s[head]))) --head;
  std::size_t tail = s.size() - max_chars / 4;
  while (tail < s.size() && utf8_continuation(static_cast<unsigned char>(s[tail]))) ++tail;
  return s.substr(0, head) + "\xE2\x80\xA6" + s.substr(tail) + " (" + std::to_string(s.size()) +
         " bytes)";
}

std::FILE* open_input_file(const std::string& path, const char* what, std::int64_t cap_bytes,
                           std::int64_t* size_bytes) {
  // O_NONBLOCK: opening a FIFO without a writer returns at once (and is then refused below).
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) {
    const int e = errno;
    fail(ErrorKind::Io, what, " '", path_excerpt(path), "': cannot open for reading (",
         std::strerror(e), ")");
  }
  struct stat st;
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    fail(ErrorKind::Io, what, " '", path_excerpt(path), "': cannot stat (", std::strerror(e), ")");
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    fail(ErrorKind::Io, what, " '", path_excerpt(path), "': not a regular file (",
         file_type(st.st_mode), ")");
  }
  if (static_cast<std::int64_t>(st.st_size) > cap_bytes) {
    ::close(fd);
    fail(ErrorKind::InvalidArgument, what, " '", path_excerpt(path),
         "': ", static_cast<long long>(st.st_size), " bytes, more than the limit of ", cap_bytes,
         " bytes for this kind of file");
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  std::FILE* f = ::fdopen(fd, "rb");
  if (!f) {
    ::close(fd);
    fail(ErrorKind::Io, what, " '", path_excerpt(path), "': cannot open for reading");
  }
  if (size_bytes) *size_bytes = static_cast<std::int64_t>(st.st_size);
  return f;
}

std::string read_input_file(const std::string& path, const char* what, std::int64_t cap_bytes) {
  std::int64_t size = 0;
  std::FILE* f = open_input_file(path, what, cap_bytes, &size);
  std::string out;
  out.resize(static_cast<std::size_t>(size) + 1);
  std::size_t got = 0;
  // One byte more than the size fstat gave: a file that grew is read up to the cap and refused.
  for (;;) {
    if (got == out.size()) {
      if (static_cast<std::int64_t>(got) > cap_bytes) break;
      out.resize(std::min<std::size_t>(out.size() * 2, static_cast<std::size_t>(cap_bytes) + 1));
    }
    const std::size_t n = std::fread(&out[got], 1, out.size() - got, f);
    got += n;
    if (n == 0) break;
  }
  const bool error = std::ferror(f) != 0;
  std::fclose(f);
  if (error) fail(ErrorKind::Io, what, " '", path_excerpt(path), "': read error");
  if (static_cast<std::int64_t>(got) > cap_bytes)
    fail(ErrorKind::InvalidArgument, what, " '", path_excerpt(path), "': more than the limit of ",
         cap_bytes, " bytes for this kind of file");
  out.resize(got);
  return out;
}

}  // namespace aerial
