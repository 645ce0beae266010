#include "core/io/file_write.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdlib>
#include <cstring>

#include "core/common/error.hpp"
#include "core/common/work_counters.hpp"

namespace aerial {
namespace {

std::string errno_text(int e) { return std::strerror(e); }

// Temporary files: kTempPrefix<pid>-<n>kTempSuffix in the target's directory.
constexpr const char* kTempPrefix = ".aerial-";
constexpr const char* kTempSuffix = ".tmp";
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

// The file that is to be replaced: the path itself, or where its symlink(s) point.
std::string resolve_target(const std::string& path, bool* exists, struct stat* old) {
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
  *old = st;
  return target;
}

// The writer's pid in a temporary name kTempPrefix<pid>-<n>.tmp; 0 when `name` is not one.
pid_t temp_owner(const char* name) {
  const std::size_t prefix = std::strlen(kTempPrefix);
  if (std::strncmp(name, kTempPrefix, prefix) != 0) return 0;
  const char* p = name + prefix;
  char* end = nullptr;
  errno = 0;
  const long pid = std::strtol(p, &end, 10);
  if (errno != 0 || end == p || *end != '-' || pid <= 0 || pid > INT_MAX) return 0;
  const char* n = end + 1;
  std::strtoul(n, &end, 10);
  if (end == n || std::strcmp(end, kTempSuffix) != 0) return 0;
  return static_cast<pid_t>(pid);
}

// Removes the temporary files in `dir` that writers left when they died mid-write (kill -9, a
// crash, a power cut): named as this writer names its own, with the pid of a process that no
// longer exists and not locked (each writer holds an flock on its temporary file while it writes).
// Best effort: a file that cannot be removed stays.
void remove_stale_temporaries(const std::string& dir) {
  DIR* d = opendir(dir.c_str());
  if (!d) return;
  const pid_t self = getpid();
  while (const dirent* e = readdir(d)) {
    const pid_t owner = temp_owner(e->d_name);
    if (owner == 0 || owner == self) continue;
    if (kill(owner, 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to probe)
    const std::string p = dir + "/" + e->d_name;
    const int fd = open(p.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) continue;
    struct stat st;
    if (fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && flock(fd, LOCK_EX | LOCK_NB) == 0)
      unlink(p.c_str());
    close(fd);
  }
  closedir(d);
}

}  // namespace

void write_file_replace(const std::string& path, const void* data, std::size_t size) {
  if (path.empty()) fail(ErrorKind::Io, "path is empty");
  bool exists = false;
  struct stat old {};
  const std::string target = resolve_target(path, &exists, &old);
  const std::string dir = dir_of(target);
  remove_stale_temporaries(dir);
  static std::atomic<unsigned> counter{0};
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    // A short name of its own (not the target's name with a suffix): it fits wherever the
    // target's name does, even one of NAME_MAX bytes.
    tmp = dir + "/" + kTempPrefix + std::to_string(getpid()) + "-" +
          std::to_string(counter.fetch_add(1)) + kTempSuffix;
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
  // Held until the file is closed: a writer that finds this file sees it is not stale.
  if (flock(fd, LOCK_EX | LOCK_NB) != 0 && errno != ENOLCK && errno != EINVAL && errno != ENOSYS)
    give_up("cannot lock the temporary file", errno);
  if (exists) {
    // Owner and group of the file replaced. Only root (CAP_CHOWN) may give a file away; another
    // writer keeps the group when it belongs to it, and otherwise the new file is the writer's
    // (EPERM: the documented outcome, not an error).
    if (fchown(fd, old.st_uid, old.st_gid) != 0) {
      if (errno != EPERM) give_up("cannot set the owner", errno);
      if (fchown(fd, static_cast<uid_t>(-1), old.st_gid) != 0 && errno != EPERM)
        give_up("cannot set the group", errno);
    }
    // After fchown, which clears the set-user-ID and set-group-ID bits.
    if (fchmod(fd, old.st_mode & 07777) != 0) give_up("cannot set the permissions", errno);
  }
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
