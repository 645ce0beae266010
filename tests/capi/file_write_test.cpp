// Files are never lost. Every writer (aerial_image_save for PNG,
// JPEG and EXR; aerial_lut_write_exr) writes a temporary file beside the target, checks every
// write and the close, then renames it over the target. A failure leaves the old file
// intact, no temporary file behind, and a non-zero status. A full disk is simulated with
// RLIMIT_FSIZE (writes past it fail with EFBIG), which needs no mount; the tmpfs variant is in
// tests/cli/file_write_test.sh.
#include <dirent.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "aerial/aerial.h"
#include "tests/capi/owned_image.hpp"

namespace {

std::string read_all(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void write_all(const std::string& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary);
  f << bytes;
}

std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d))
      if (std::string(e->d_name) != "." && std::string(e->d_name) != "..") out.push_back(e->d_name);
    closedir(d);
  }
  return out;
}

struct TempDir {
  std::string path;
  TempDir() {
    char t[] = "/tmp/aerial_file_write_XXXXXX";
    path = mkdtemp(t);
  }
  ~TempDir() {
    for (const auto& e : entries(path)) std::remove((path + "/" + e).c_str());
    rmdir(path.c_str());
  }
};

// A noisy 256×256 RGB image: its PNG is far larger than the 4 KiB the tests allow.
struct Noise {
  std::vector<unsigned char> px = std::vector<unsigned char>(256 * 256 * 3);
  aerial_image_view view{};
  Noise() {
    unsigned s = 12345;
    for (auto& b : px) b = static_cast<unsigned char>((s = s * 1103515245u + 12345u) >> 24);
    view.data = px.data();
    view.width = view.height = 256;
    view.stride_bytes = 256 * 3;
    view.format = AERIAL_PIXEL_FORMAT_RGB8;
    view.transfer = AERIAL_TRANSFER_FUNCTION_SRGB;
  }
};

// Runs f with the file size limit at `bytes` (SIGXFSZ ignored, so write() fails with EFBIG).
template <typename F>
aerial_status with_file_size_limit(rlim_t bytes, F&& f) {
  rlimit old;
  getrlimit(RLIMIT_FSIZE, &old);
  rlimit lim = old;
  lim.rlim_cur = bytes;
  auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  setrlimit(RLIMIT_FSIZE, &lim);
  const aerial_status s = f();
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  return s;
}

aerial_status write_lut(const std::string& path, int width) {
  aerial_context* ctx = nullptr;
  if (aerial_context_create(nullptr, &ctx) != AERIAL_OK) return AERIAL_ERROR_INTERNAL;
  aerial_atmosphere atm;
  aerial_atmosphere_defaults(&atm);
  aerial_lut_desc d;
  aerial_lut_desc_defaults(&d);
  d.width = width;
  uint64_t bytes = 0;
  aerial_lut_size_bytes(&d, &bytes);
  std::vector<unsigned char> texels(bytes);
  aerial_status s = aerial_lut_fill(ctx, &atm, &d, texels.data(), bytes);
  if (s == AERIAL_OK) s = aerial_lut_write_exr(&d, texels.data(), path.c_str());
  aerial_context_destroy(ctx);
  return s;
}

}  // namespace

TEST(FileWrite, FailedWriteKeepsTheOldFile) {
  TempDir dir;
  Noise noise;
  const std::string old_bytes = "the old file: must survive a failed write\n";
  for (const char* ext : {"png", "jpg", "exr"}) {
    const std::string keep = dir.path + "/keep." + ext;
    write_all(keep, old_bytes);
    const aerial_status s = with_file_size_limit(
        4096, [&] { return aerial_image_save(keep.c_str(), &noise.view, nullptr); });
    EXPECT_EQ(s, AERIAL_ERROR_IO) << ext << ": " << aerial_last_error();
    EXPECT_TRUE(read_all(keep) == old_bytes) << ext << ": the old file was changed";
  }
  {
    const std::string keep = dir.path + "/keep_lut.exr";
    write_all(keep, old_bytes);
    const aerial_status s = with_file_size_limit(4096, [&] { return write_lut(keep, 4096); });
    EXPECT_EQ(s, AERIAL_ERROR_IO) << aerial_last_error();
    EXPECT_TRUE(read_all(keep) == old_bytes) << "lut: the old file was changed";
  }
  // a new file that cannot be written completely is not left behind half-written
  const std::string fresh = dir.path + "/new.png";
  EXPECT_EQ(with_file_size_limit(
                4096, [&] { return aerial_image_save(fresh.c_str(), &noise.view, nullptr); }),
            AERIAL_ERROR_IO);
  struct stat st;
  EXPECT_NE(stat(fresh.c_str(), &st), 0) << "a partial new.png was left behind";
  // no temporary files left: only the four old files
  EXPECT_EQ(entries(dir.path).size(), 4u);
}

TEST(FileWrite, SuccessfulWriteReplacesAndKeepsPermissions) {
  TempDir dir;
  Noise noise;
  const std::string keep = dir.path + "/keep.png";
  write_all(keep, "old");
  chmod(keep.c_str(), 0640);
  ASSERT_EQ(aerial_image_save(keep.c_str(), &noise.view, nullptr), AERIAL_OK)
      << aerial_last_error();
  struct stat st;
  ASSERT_EQ(stat(keep.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  TestImage back_owner;
  aerial_image_view& back = back_owner.view;
  ASSERT_EQ(back_owner.load(keep.c_str()), AERIAL_OK) << aerial_last_error();
  EXPECT_EQ(back.width, 256);
  back_owner.reset();
  EXPECT_EQ(entries(dir.path).size(), 1u);
}

TEST(FileWrite, SymlinkToDevFullIsAnError) {
  TempDir dir;
  Noise noise;
  for (const char* ext : {"png", "jpg", "exr"}) {
    const std::string link = dir.path + "/out." + ext;
    ASSERT_EQ(symlink("/dev/full", link.c_str()), 0);
    EXPECT_EQ(aerial_image_save(link.c_str(), &noise.view, nullptr), AERIAL_ERROR_IO) << ext;
    EXPECT_NE(std::string(aerial_last_error()).find("not a regular file"), std::string::npos)
        << aerial_last_error();
    struct stat st;
    ASSERT_EQ(lstat(link.c_str(), &st), 0);
    EXPECT_TRUE(S_ISLNK(st.st_mode)) << ext << ": the link was replaced";
  }
  const std::string lut = dir.path + "/lut.exr";
  ASSERT_EQ(symlink("/dev/full", lut.c_str()), 0);
  EXPECT_EQ(write_lut(lut, 64), AERIAL_ERROR_IO) << aerial_last_error();
  // a directory is not a file either
  const std::string sub = dir.path + "/sub.png";
  ASSERT_EQ(mkdir(sub.c_str(), 0755), 0);
  EXPECT_EQ(aerial_image_save(sub.c_str(), &noise.view, nullptr), AERIAL_ERROR_IO);
  rmdir(sub.c_str());
}

TEST(FileWrite, SymlinkToRegularFileIsWrittenThrough) {
  TempDir dir;
  Noise noise;
  const std::string real = dir.path + "/real.png", link = dir.path + "/link.png";
  write_all(real, "old");
  ASSERT_EQ(symlink("real.png", link.c_str()), 0);
  ASSERT_EQ(aerial_image_save(link.c_str(), &noise.view, nullptr), AERIAL_OK)
      << aerial_last_error();
  struct stat st;
  ASSERT_EQ(lstat(link.c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode)) << "the link stays a link";
  EXPECT_GT(read_all(real).size(), 1000u) << "the file it points to got the image";
  EXPECT_EQ(entries(dir.path).size(), 2u);
}

// Owner and group are kept. As root (CI runs as root): a file of nobody's (uid and gid 65534),
// mode 0640, overwritten, is still nobody's and 0640. As another user, which may not give a file
// away (fchown: EPERM, the documented outcome): the write succeeds and the file is the writer's.
TEST(FileWrite, OverwriteKeepsOwnerGroupAndMode) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root (chown to another user)";
  constexpr uid_t kNobody = 65534;
  constexpr gid_t kNogroup = 65534;
  TempDir dir;
  Noise noise;
  const std::string f = dir.path + "/theirs.png";
  write_all(f, "old");
  ASSERT_EQ(chown(f.c_str(), kNobody, kNogroup), 0);
  ASSERT_EQ(chmod(f.c_str(), 0640), 0);
  ASSERT_EQ(aerial_image_save(f.c_str(), &noise.view, nullptr), AERIAL_OK) << aerial_last_error();
  struct stat st;
  ASSERT_EQ(stat(f.c_str(), &st), 0);
  EXPECT_EQ(st.st_uid, kNobody);
  EXPECT_EQ(st.st_gid, kNogroup);
  EXPECT_EQ(st.st_mode & 07777, 0640u);
  EXPECT_GT(st.st_size, 1000);

  // a writer that is not root, overwriting root's file in a folder open to it
  constexpr uid_t kWriter = 65533;
  const std::string g = dir.path + "/roots.png";
  write_all(g, "old");
  ASSERT_EQ(chmod(g.c_str(), 0666), 0);
  ASSERT_EQ(chmod(dir.path.c_str(), 0777), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (setgid(kWriter) != 0 || setuid(kWriter) != 0) _exit(3);
    _exit(aerial_image_save(g.c_str(), &noise.view, nullptr) == AERIAL_OK ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the non-root write failed";
  ASSERT_EQ(stat(g.c_str(), &st), 0);
  EXPECT_EQ(st.st_uid, kWriter) << "the file becomes its writer's";
  EXPECT_EQ(st.st_mode & 0777, 0666u);
  EXPECT_EQ(entries(dir.path).size(), 2u);
}

// A hard link is replaced, not written through: the named path gets the new file, the other
// name keeps the old contents.
TEST(FileWrite, HardLinkIsReplacedAndItsOtherNameKeepsTheOldFile) {
  TempDir dir;
  Noise noise;
  const std::string a = dir.path + "/a.png", b = dir.path + "/b.png";
  write_all(a, "old");
  ASSERT_EQ(link(a.c_str(), b.c_str()), 0);
  ASSERT_EQ(aerial_image_save(a.c_str(), &noise.view, nullptr), AERIAL_OK) << aerial_last_error();
  EXPECT_GT(read_all(a).size(), 1000u);
  EXPECT_EQ(read_all(b), "old");
  struct stat st;
  ASSERT_EQ(stat(b.c_str(), &st), 0);
  EXPECT_EQ(st.st_nlink, 1u);
}

// The temporary name does not grow with the target's: names of 254 and 255 bytes (NAME_MAX) are
// written.
TEST(FileWrite, NamesOf254And255BytesAreWritten) {
  TempDir dir;
  Noise noise;
  for (const std::size_t length : {254u, 255u}) {
    SCOPED_TRACE(length);
    const std::string name = std::string(length - 4, 'n') + ".png";
    ASSERT_EQ(name.size(), length);
    const std::string f = dir.path + "/" + name;
    ASSERT_EQ(aerial_image_save(f.c_str(), &noise.view, nullptr), AERIAL_OK) << aerial_last_error();
    ASSERT_EQ(aerial_image_save(f.c_str(), &noise.view, nullptr), AERIAL_OK) << aerial_last_error();
    EXPECT_GT(read_all(f).size(), 1000u);
  }
  EXPECT_EQ(entries(dir.path).size(), 2u);
}

// A writer killed (SIGKILL) mid-write leaves its temporary file; the next write into the folder
// removes it, and leaves the temporary file of a live writer alone. The child dies inside write():
// past a 64 KiB file size limit the kernel raises SIGXFSZ, whose handler sends SIGKILL.
extern "C" void kill_self_on_sigxfsz(int) { raise(SIGKILL); }

TEST(FileWrite, TemporaryFileOfAWriterKilledMidWriteIsRemovedByTheNextWrite) {
  TempDir dir;
  Noise noise;
  const std::string f = dir.path + "/out.png";
  write_all(f, "old");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::signal(SIGXFSZ, kill_self_on_sigxfsz);
    rlimit lim{64 << 10, 64 << 10};
    setrlimit(RLIMIT_FSIZE, &lim);
    aerial_image_save(f.c_str(), &noise.view, nullptr);
    _exit(0);  // not reached: killed inside the write
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "status " << status;
  std::vector<std::string> left = entries(dir.path);
  ASSERT_EQ(left.size(), 2u) << "the killed writer left no temporary file";
  EXPECT_EQ(read_all(f), "old");
  // a live writer's temporary file (the test's parent is alive), which must stay
  const std::string live = dir.path + "/.aerial-" + std::to_string(getppid()) + "-7.tmp";
  write_all(live, "a live writer's bytes");
  ASSERT_EQ(aerial_image_save((dir.path + "/other.png").c_str(), &noise.view, nullptr), AERIAL_OK)
      << aerial_last_error();
  left = entries(dir.path);
  std::sort(left.begin(), left.end());
  const std::vector<std::string> want = {".aerial-" + std::to_string(getppid()) + "-7.tmp",
                                         "other.png", "out.png"};
  EXPECT_EQ(left, want);
  std::remove(live.c_str());
}
