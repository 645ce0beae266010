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
#include <unistd.h>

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
