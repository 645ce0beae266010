#include "core/io/file_write.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>

#include "core/common/error.hpp"
#include "core/common/work_counters.hpp"

namespace aerial {
namespace {

std::string errno_text(int e) { return std::strerror(e); }

// Power-loss durability, asked for with AERIAL_FSYNC=1 (file_write.hpp).
bool durability_asked() {
  const char* v = std::getenv("AERIAL_FSYNC");
  return v && std::strcmp(v, "1") == 0;
}

std::string dir_of(const std::string& p) {
  const auto slash = p.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return p.substr(0, slash);
}

std::string base_of(const std::string& p) {
  const auto slash = p.find_last_of('/');
  return slash == std::string::npos ? p : p.substr(slash + 1);
}

// The file that is to be replaced: the path itself, or where its symlink(s) point.
std::string resolve_target(const std::string& path, bool* exists, mode_t* mode) {
  struct stat ls;
  *exists = false;
  if (lstat(path.c_str(), &ls) != 0) {
    if (errno == ENOENT) return path;
    fail(ErrorKind::Io, "path '", path, "': ", errno_text(errno));
  }
  std::string target = path;
  if (S_ISLNK(ls.st_mode)) {
    char* real = realpath(path.c_str(), nullptr);
    if (!real)
      fail(ErrorKind::Io, "path '", path, "': a symlink that does not resolve (", errno_text(errno),
           "); not written");
    target = real;
    std::free(real);
  }
  struct stat st;
  if (stat(target.c_str(), &st) != 0) fail(ErrorKind::Io, "path '", path, "': ", errno_text(errno));
  if (!S_ISREG(st.st_mode))
    fail(ErrorKind::Io, "path '", path, "'",
         target == path ? std::string() : " (-> '" + target + "')",
         ": not a regular file; only regular files are replaced");
  *exists = true;
  *mode = st.st_mode & 07777;
  return target;
}

}  // namespace

void write_file_replace(const std::string& path, const void* data, std::size_t size) {
  if (path.empty()) fail(ErrorKind::Io, "path is empty");
  bool exists = false;
  mode_t mode = 0;
  const std::string target = resolve_target(path, &exists, &mode);
  const std::string dir = dir_of(target);
  static std::atomic<unsigned> counter{0};
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    tmp = dir + "/." + base_of(target) + ".tmp-" + std::to_string(getpid()) + "-" +
          std::to_string(counter.fetch_add(1));
    fd = open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST)
      fail(ErrorKind::Io, "path '", path, "': cannot create a temporary file in '", dir,
           "': ", errno_text(errno));
  }
  if (fd < 0) fail(ErrorKind::Io, "path '", path, "': no free temporary name in '", dir, "'");
  auto give_up = [&](const char* what, int e) {
    if (fd >= 0) close(fd);
    unlink(tmp.c_str());
    fail(ErrorKind::Io, "path '", path, "': ", what, ": ", errno_text(e),
         exists ? " (the existing file is unchanged)" : "");
  };
  if (exists && fchmod(fd, mode) != 0) give_up("cannot set the permissions", errno);
  const char* p = static_cast<const char*>(data);
  std::size_t left = size;
  while (left > 0) {
    const ssize_t n = write(fd, p, left > (1u << 30) ? (1u << 30) : left);
    if (n < 0) {
      if (errno == EINTR) continue;
      give_up("write failed", errno);
    }
    if (n == 0) give_up("write failed", ENOSPC);
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  const bool durable = durability_asked();
  if (durable) {
    count_work(work_counters().file_syncs, 1);
    if (fsync(fd) != 0) give_up("fsync failed", errno);
  }
  const int closed = close(fd);
  fd = -1;
  if (closed != 0) give_up("close failed", errno);
  if (rename(tmp.c_str(), target.c_str()) != 0) give_up("rename failed", errno);
  // Make the rename itself durable (best effort: not every file system syncs directories).
  const int dfd = durable ? open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC) : -1;
  if (dfd >= 0) {
    count_work(work_counters().file_syncs, 1);
    fsync(dfd);
    close(dfd);
  }
}

}  // namespace aerial
