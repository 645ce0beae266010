// Out of memory is AERIAL_ERROR_OUT_OF_MEMORY, not IO or PARSE: images whose headers are valid and
// within the pixel limit (11000 × 11000 = 1.21e8 < 2^27) but whose pixel buffers do not fit under
// an address-space limit. Each load runs in a child process whose RLIMIT_AS leaves a few hundred
// MB above what it already maps, so the decode buffer (363 MB for 8-bit RGB, 1.45 GB for float)
// cannot be allocated while everything before it can.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "aerial/aerial.h"

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define AERIAL_OOM_TEST_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define AERIAL_OOM_TEST_SANITIZED 1
#endif

namespace {

constexpr std::uint32_t kSide = 11000;  // under the default pixel limit, 363 MB as RGB8
// Address space the child may map beyond what it maps when the limit is set: enough for the
// decoders' own structures, far below the pixel buffers.
constexpr std::uint64_t kHeadroomBytes = 256ull << 20;

std::uint32_t crc32(const unsigned char* p, std::size_t n, std::uint32_t crc = 0) {
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

void put32(std::vector<unsigned char>& b, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<unsigned char>(v >> s));
}

void chunk(std::vector<unsigned char>& b, const char* type,
           const std::vector<unsigned char>& data) {
  put32(b, static_cast<std::uint32_t>(data.size()));
  std::vector<unsigned char> td(type, type + 4);
  td.insert(td.end(), data.begin(), data.end());
  b.insert(b.end(), td.begin(), td.end());
  put32(b, crc32(td.data(), td.size()));
}

// A PNG whose IHDR says kSide² RGB8; the IDAT after it is never reached.
std::string write_png(const std::string& path) {
  std::vector<unsigned char> b = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<unsigned char> ihdr;
  put32(ihdr, kSide);
  put32(ihdr, kSide);
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});
  chunk(b, "IHDR", ihdr);
  chunk(b, "IDAT", {0x78, 0x9C, 0x63, 0x00, 0x00});
  chunk(b, "IEND", {});
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), b.size());
  return path;
}

// A small JPEG saved by the library with its SOF0 frame size patched to kSide².
std::string write_jpeg(const std::string& path) {
  std::vector<unsigned char> px(16 * 16 * 3, 128);
  aerial_image_view v{};
  v.data = px.data();
  v.width = v.height = 16;
  v.stride_bytes = 16 * 3;
  v.format = AERIAL_PIXEL_FORMAT_RGB8;
  v.transfer = AERIAL_TRANSFER_FUNCTION_SRGB;
  if (aerial_image_save(path.c_str(), &v, nullptr) != AERIAL_OK) return "";
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), {});
  for (std::size_t i = 2; i + 9 < b.size(); ++i)
    if (b[i] == 0xFF && b[i + 1] == 0xC0) {  // SOF0: length(2) precision(1) height(2) width(2)
      b[i + 5] = kSide >> 8, b[i + 6] = kSide & 0xFF;
      b[i + 7] = kSide >> 8, b[i + 8] = kSide & 0xFF;
      std::ofstream(path, std::ios::binary)
          .write(reinterpret_cast<const char*>(b.data()), b.size());
      return path;
    }
  return "";
}

std::uint64_t mapped_bytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmSize:", 0) == 0) return std::stoull(line.substr(7)) * 1024;
  return 0;
}

// Loads `path` in a child under the address-space limit; returns "status|message".
std::string load_in_child(const std::string& path) {
  int fds[2];
  if (pipe(fds) != 0) return "pipe failed";
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    rlimit lim{};
    lim.rlim_cur = lim.rlim_max = mapped_bytes() + kHeadroomBytes;
    setrlimit(RLIMIT_AS, &lim);
    aerial_image* img = nullptr;
    const aerial_status s = aerial_image_load(nullptr, path.c_str(), &img);
    const std::string out = std::to_string(static_cast<int>(s)) + "|" + aerial_last_error();
    if (write(fds[1], out.data(), out.size()) < 0) _exit(2);
    _exit(0);
  }
  close(fds[1]);
  std::string got;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) got.append(buf, n);
  close(fds[0]);
  int wstatus = 0;
  waitpid(pid, &wstatus, 0);
  if (!WIFEXITED(wstatus)) return "child died (signal " + std::to_string(WTERMSIG(wstatus)) + ")";
  return got;
}

class OutOfMemory : public ::testing::Test {
 protected:
  void SetUp() override {
#ifdef AERIAL_OOM_TEST_SANITIZED
    GTEST_SKIP() << "sanitizer runtimes reserve terabytes of address space: RLIMIT_AS cannot "
                    "bound the allocator here";
#endif
  }
};

void expect_out_of_memory(const std::string& path) {
  ASSERT_FALSE(path.empty());
  const std::string got = load_in_child(path);
  const std::string want = std::to_string(AERIAL_ERROR_OUT_OF_MEMORY) + "|";
  EXPECT_EQ(got.rfind(want, 0), 0u) << path << ": " << got;
  EXPECT_NE(got.find("out of memory"), std::string::npos) << got;
  std::remove(path.c_str());
}

TEST_F(OutOfMemory, PngPixelBufferIsOutOfMemory) {
  expect_out_of_memory(write_png(::testing::TempDir() + "/aerial_oom.png"));
}

TEST_F(OutOfMemory, JpegPixelBufferIsOutOfMemory) {
  expect_out_of_memory(write_jpeg(::testing::TempDir() + "/aerial_oom.jpg"));
}

}  // namespace
