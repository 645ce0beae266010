// Issue 10 row 7 / deliverable 3: bounded memory. A 12 KB EXR claiming 20000×20000 pixels took
// 5.4 GB and 22 s before failing; a PNG claiming 100000² was AERIAL_ERROR_INTERNAL. Every decoder
// now reads the declared size first (PNG IHDR, JPEG SOFn, EXR dataWindow) and refuses more than the
// pixel limit with INVALID_ARGUMENT before allocating: the context's (aerial_context_options
// .max_image_pixels, for aerial_context_image_load / aerial_context_video_open) or, for the loaders
// without a context, the process-wide one (aerial_set_max_image_pixels); both default to 2^27.
// Outside sanitizer builds the test runs under a 4 GiB address-space limit (RLIMIT_AS); ASan
// reserves terabytes of shadow memory, so there the limit is skipped (the timing still holds).
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <climits>
#include <cstddef>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "aerial/aerial.h"

#if defined(__SANITIZE_ADDRESS__)
#define AERIAL_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define AERIAL_TEST_ASAN 1
#endif
#endif

namespace {

void put_be32(std::string& s, uint32_t v) {
  for (int i = 3; i >= 0; --i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void put_le32(std::string& s, int32_t v) {
  for (int i = 0; i < 4; ++i)
    s.push_back(static_cast<char>((static_cast<uint32_t>(v) >> (8 * i)) & 0xFF));
}

uint32_t crc32(const std::string& d) {
  uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : d) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

void png_chunk(std::string& out, const char* type, const std::string& data) {
  put_be32(out, static_cast<uint32_t>(data.size()));
  const std::string td = std::string(type, 4) + data;
  out += td;
  put_be32(out, crc32(td));
}

// A valid PNG signature and IHDR (8-bit RGB) claiming w×h, a few zlib bytes of IDAT, IEND.
std::string crafted_png(uint32_t w, uint32_t h) {
  std::string s = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  put_be32(ihdr, w);
  put_be32(ihdr, h);
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);
  png_chunk(s, "IHDR", ihdr);
  png_chunk(s, "IDAT", std::string("\x78\x9c\x63\x00\x00\x00\x01\x00\x01", 9));
  png_chunk(s, "IEND", "");
  return s;
}

void exr_attr(std::string& s, const char* name, const char* type, const std::string& value) {
  s += name;
  s.push_back('\0');
  s += type;
  s.push_back('\0');
  put_le32(s, static_cast<int32_t>(value.size()));
  s += value;
}

// A ZIP-compressed (16 lines per block) scanline EXR claiming a w×h FLOAT RGB image: header, its
// line offset table (so OpenEXR opens it), and no pixel data: ~10 KB for 20000².
std::string crafted_exr(int32_t w, int32_t h) {
  std::string s("\x76\x2f\x31\x01\x02\x00\x00\x00", 8);
  std::string ch;
  for (const char* name : {"B", "G", "R"}) {
    ch += name;
    ch.push_back('\0');
    put_le32(ch, 2);                   // FLOAT
    ch += std::string("\0\0\0\0", 4);  // pLinear, reserved
    put_le32(ch, 1);
    put_le32(ch, 1);
  }
  ch.push_back('\0');
  exr_attr(s, "channels", "chlist", ch);
  exr_attr(s, "compression", "compression", std::string("\x03", 1));  // ZIP
  std::string box;
  for (int32_t v : {0, 0, w - 1, h - 1}) put_le32(box, v);
  exr_attr(s, "dataWindow", "box2i", box);
  exr_attr(s, "displayWindow", "box2i", box);
  exr_attr(s, "lineOrder", "lineOrder", std::string("\0", 1));
  std::string one;
  put_le32(one, 0x3f800000);
  exr_attr(s, "pixelAspectRatio", "float", one);
  exr_attr(s, "screenWindowCenter", "v2f", std::string(8, '\0'));
  exr_attr(s, "screenWindowWidth", "float", one);
  s.push_back('\0');
  const int64_t blocks = (static_cast<int64_t>(h) + 15) / 16;
  const uint64_t data = s.size() + 8 * blocks;
  for (int64_t i = 0; i < blocks; ++i)
    for (int k = 0; k < 8; ++k) s.push_back(static_cast<char>((data >> (8 * k)) & 0xFF));
  return s;
}

// SOI, APP0, a baseline SOF0 claiming w×h (JPEG sizes are 16-bit), SOS, EOI.
std::string crafted_jpeg(uint16_t w, uint16_t h) {
  std::string s("\xFF\xD8\xFF\xE0\x00\x10JFIF\x00\x01\x01\x00\x00\x01\x00\x01\x00\x00", 20);
  s += std::string("\xFF\xC0\x00\x11\x08", 5);
  s.push_back(static_cast<char>(h >> 8));
  s.push_back(static_cast<char>(h & 0xFF));
  s.push_back(static_cast<char>(w >> 8));
  s.push_back(static_cast<char>(w & 0xFF));
  s += std::string("\x03\x01\x22\x00\x02\x11\x01\x03\x11\x01", 10);
  // a scan header and a few entropy-coded bytes, then EOI (a complete-looking file)
  s += std::string("\xFF\xDA\x00\x0C\x03\x01\x00\x02\x11\x03\x11\x00\x3F\x00", 14);
  s += std::string("\x12\x34\x56\x78\xFF\xD9", 6);
  return s;
}

std::string write_temp(const std::string& name, const std::string& bytes) {
  const std::string p =
      ::testing::TempDir() + "/aerial_limits_" + std::to_string(getpid()) + "_" + name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

void limit_address_space() {
#ifdef AERIAL_TEST_ASAN
  std::printf("ASan build: the 4 GiB address-space limit is skipped (ASan's shadow needs more)\n");
#else
  rlimit r{4294967296ull, 4294967296ull};
  rlimit old;
  getrlimit(RLIMIT_AS, &old);
  if (old.rlim_max != RLIM_INFINITY && old.rlim_max < r.rlim_max) r.rlim_max = old.rlim_max;
  r.rlim_cur = r.rlim_max;
  ASSERT_EQ(setrlimit(RLIMIT_AS, &r), 0);
#endif
}

// A context with the default options: its loader must refuse the same crafted files.
aerial_context* default_context() {
  static aerial_context* ctx = [] {
    aerial_context* c = nullptr;
    aerial_context_create(nullptr, &c);
    return c;
  }();
  return ctx;
}

void expect_refused(const std::string& path, const char* what, bool remove = true) {
  const auto t0 = std::chrono::steady_clock::now();
  aerial_image_view img{};
  const aerial_status s = aerial_image_load(path.c_str(), &img);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(s, AERIAL_ERROR_INVALID_ARGUMENT)
      << what << ": " << aerial_status_name(s) << " " << aerial_last_error();
  EXPECT_NE(std::string(aerial_last_error()).find("more than the limit"), std::string::npos)
      << what << ": " << aerial_last_error();
  EXPECT_LT(sec, 5.0) << what;
  if (s == AERIAL_OK) aerial_image_free(&img);
  const auto t1 = std::chrono::steady_clock::now();
  const aerial_status sc = aerial_context_image_load(default_context(), path.c_str(), &img);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), 5.0);
  EXPECT_EQ(sc, AERIAL_ERROR_INVALID_ARGUMENT)
      << what << " (context loader): " << aerial_status_name(sc) << " " << aerial_last_error();
  if (sc == AERIAL_OK) aerial_image_free(&img);
  if (remove) std::remove(path.c_str());
}

}  // namespace

TEST(DecodeLimits, CraftedHeadersAreRefusedBeforeAllocating) {
  ASSERT_NE(default_context(), nullptr);  // created before the address space is limited
  limit_address_space();
  for (int32_t n : {20000, 65536, 100000}) {
    const std::string tag = std::to_string(n);
    expect_refused(write_temp(tag + ".png", crafted_png(n, n)), ("PNG " + tag + "²").c_str());
    expect_refused(write_temp(tag + ".exr", crafted_exr(n, n)), ("EXR " + tag + "²").c_str());
  }
  expect_refused(write_temp("65535.jpg", crafted_jpeg(65535, 65535)), "JPEG 65535²");
  expect_refused(write_temp("20000.jpg", crafted_jpeg(20000, 20000)), "JPEG 20000²");
}

TEST(DecodeLimits, TheLimitIsConfigurable) {
  int64_t limit = 0;
  ASSERT_EQ(aerial_get_max_image_pixels(&limit), AERIAL_OK);
  EXPECT_EQ(limit, AERIAL_DEFAULT_MAX_IMAGE_PIXELS);
  std::vector<unsigned char> px(16 * 16 * 3, 100);
  aerial_image_view v{px.data(), 16, 16, 48, AERIAL_PIXEL_RGB8, AERIAL_TRANSFER_SRGB};
  for (const char* ext : {"png", "exr", "jpg"}) {
    const std::string path = write_temp(std::string("small.") + ext, "");
    ASSERT_EQ(aerial_image_save(path.c_str(), &v, nullptr), AERIAL_OK) << aerial_last_error();
    ASSERT_EQ(aerial_set_max_image_pixels(255), AERIAL_OK);
    aerial_image_view img{};
    EXPECT_EQ(aerial_image_load(path.c_str(), &img), AERIAL_ERROR_INVALID_ARGUMENT) << ext;
    ASSERT_EQ(aerial_set_max_image_pixels(256), AERIAL_OK);
    ASSERT_EQ(aerial_image_load(path.c_str(), &img), AERIAL_OK)
        << ext << ": " << aerial_last_error();
    aerial_image_free(&img);
    ASSERT_EQ(aerial_set_max_image_pixels(0), AERIAL_OK);  // back to the default
    std::remove(path.c_str());
  }
  ASSERT_EQ(aerial_get_max_image_pixels(&limit), AERIAL_OK);
  EXPECT_EQ(limit, AERIAL_DEFAULT_MAX_IMAGE_PIXELS);
  EXPECT_EQ(aerial_set_max_image_pixels(-1), AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(aerial_last_error()).find("max_pixels"), std::string::npos);
  EXPECT_EQ(aerial_get_max_image_pixels(nullptr), AERIAL_ERROR_INVALID_ARGUMENT);
}

namespace {
aerial_context* context_with_limit(int64_t max_pixels, uint32_t struct_size = 0) {
  aerial_context_options o;
  EXPECT_EQ(aerial_context_options_defaults(&o), AERIAL_OK);
  o.max_image_pixels = max_pixels;
  if (struct_size) o.struct_size = struct_size;
  aerial_context* c = nullptr;
  EXPECT_EQ(aerial_context_create(&o, &c), AERIAL_OK) << aerial_last_error();
  return c;
}
}  // namespace

// Deliverable 3: the limit is configurable in the context, and one context's limit neither sees
// nor changes another's or the process-wide one.
TEST(DecodeLimits, TheLimitIsPerContext) {
  std::vector<unsigned char> px(16 * 16 * 3, 100);
  aerial_image_view v{px.data(), 16, 16, 48, AERIAL_PIXEL_RGB8, AERIAL_TRANSFER_SRGB};
  aerial_context* small = context_with_limit(255);
  aerial_context* exact = context_with_limit(256);
  aerial_context* dflt = context_with_limit(0);  // 0 = the default
  ASSERT_TRUE(small && exact && dflt);
  int64_t limit = 0;
  ASSERT_EQ(aerial_context_max_image_pixels(small, &limit), AERIAL_OK);
  EXPECT_EQ(limit, 255);
  ASSERT_EQ(aerial_context_max_image_pixels(dflt, &limit), AERIAL_OK);
  EXPECT_EQ(limit, AERIAL_DEFAULT_MAX_IMAGE_PIXELS);
  for (const char* ext : {"png", "exr", "jpg"}) {
    const std::string path = write_temp(std::string("ctx.") + ext, "");
    ASSERT_EQ(aerial_image_save(path.c_str(), &v, nullptr), AERIAL_OK) << aerial_last_error();
    aerial_image_view img{};
    EXPECT_EQ(aerial_context_image_load(small, path.c_str(), &img), AERIAL_ERROR_INVALID_ARGUMENT)
        << ext;
    const std::string msg = aerial_last_error();
    EXPECT_NE(msg.find("256 pixels, more than the limit of 255"), std::string::npos) << msg;
    EXPECT_NE(msg.find("max_image_pixels"), std::string::npos) << msg;
    EXPECT_EQ(img.data, nullptr);
    ASSERT_EQ(aerial_context_image_load(exact, path.c_str(), &img), AERIAL_OK)
        << aerial_last_error();
    EXPECT_EQ(img.width, 16);
    EXPECT_EQ(img.height, 16);
    aerial_image_free(&img);
    // The process-wide limit is the context-free loaders' only: a tight one leaves the default
    // context alone, and a tight context leaves aerial_image_load alone.
    ASSERT_EQ(aerial_set_max_image_pixels(10), AERIAL_OK);
    EXPECT_EQ(aerial_image_load(path.c_str(), &img), AERIAL_ERROR_INVALID_ARGUMENT) << ext;
    ASSERT_EQ(aerial_context_image_load(dflt, path.c_str(), &img), AERIAL_OK)
        << aerial_last_error();
    aerial_image_free(&img);
    ASSERT_EQ(aerial_set_max_image_pixels(0), AERIAL_OK);
    ASSERT_EQ(aerial_image_load(path.c_str(), &img), AERIAL_OK) << aerial_last_error();
    aerial_image_free(&img);
    std::remove(path.c_str());
  }
  aerial_context_destroy(small);
  aerial_context_destroy(exact);
  aerial_context_destroy(dflt);
}

TEST(DecodeLimits, ContextVideoFramesUseTheContextLimit) {
  std::vector<float> px(12 * 10 * 3, 0.5f);
  aerial_image_view v{px.data(), 12, 10, 12 * 12, AERIAL_PIXEL_RGB32F, AERIAL_TRANSFER_LINEAR};
  const std::string stem = write_temp("seq_", "");
  std::remove(stem.c_str());
  for (int i = 0; i < 2; ++i) {
    const std::string p = stem + std::to_string(i) + ".exr";
    ASSERT_EQ(aerial_image_save(p.c_str(), &v, nullptr), AERIAL_OK) << aerial_last_error();
  }
  const std::string pattern = stem + "*.exr";
  aerial_context* small = context_with_limit(119);
  aerial_context* exact = context_with_limit(120);
  ASSERT_TRUE(small && exact);
  for (aerial_context* c : {small, exact}) {
    aerial_video* video = nullptr;
    ASSERT_EQ(aerial_context_video_open(c, pattern.c_str(), &video), AERIAL_OK)
        << aerial_last_error();
    aerial_context_destroy(c);  // the limit is copied into the video
    aerial_image_view frame{};
    int32_t has_frame = 0;
    const aerial_status s = aerial_video_read(video, &frame, &has_frame);
    if (c == small) {
      EXPECT_EQ(s, AERIAL_ERROR_INVALID_ARGUMENT);
      EXPECT_NE(std::string(aerial_last_error()).find("more than the limit of 119"),
                std::string::npos)
          << aerial_last_error();
      EXPECT_EQ(has_frame, 0);
    } else {
      EXPECT_EQ(s, AERIAL_OK) << aerial_last_error();
      EXPECT_EQ(has_frame, 1);
      EXPECT_EQ(frame.width, 12);
      aerial_image_free(&frame);
    }
    aerial_video_close(video);
  }
  for (int i = 0; i < 2; ++i) std::remove((stem + std::to_string(i) + ".exr").c_str());
  aerial_video* video = nullptr;
  EXPECT_EQ(aerial_context_video_open(nullptr, pattern.c_str(), &video),
            AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(aerial_last_error()).find("context"), std::string::npos);
  EXPECT_EQ(video, nullptr);
}

TEST(DecodeLimits, ContextOptionIsRangeCheckedAndOptional) {
  for (int64_t bad : {int64_t{-1}, (int64_t{1} << 32) + 1, INT64_MIN}) {
    aerial_context_options o;
    aerial_context_options_defaults(&o);
    EXPECT_EQ(o.max_image_pixels, AERIAL_DEFAULT_MAX_IMAGE_PIXELS);
    o.max_image_pixels = bad;
    aerial_context* c = nullptr;
    EXPECT_EQ(aerial_context_create(&o, &c), AERIAL_ERROR_INVALID_ARGUMENT) << bad;
    EXPECT_NE(std::string(aerial_last_error()).find("max_image_pixels"), std::string::npos)
        << aerial_last_error();
    EXPECT_EQ(c, nullptr);
  }
  // A caller built before the field existed (struct_size ends at thread_count) gets the default,
  // whatever lies in the bytes after its struct.
  aerial_context* old =
      context_with_limit(-12345, offsetof(aerial_context_options, thread_count) + sizeof(int32_t));
  ASSERT_NE(old, nullptr);
  int64_t limit = 0;
  ASSERT_EQ(aerial_context_max_image_pixels(old, &limit), AERIAL_OK);
  EXPECT_EQ(limit, AERIAL_DEFAULT_MAX_IMAGE_PIXELS);
  EXPECT_EQ(aerial_context_max_image_pixels(old, nullptr), AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(aerial_context_max_image_pixels(nullptr, &limit), AERIAL_ERROR_INVALID_ARGUMENT);
  aerial_image_view img{};
  EXPECT_EQ(aerial_context_image_load(nullptr, "x.png", &img), AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(aerial_context_image_load(old, nullptr, &img), AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(aerial_context_image_load(old, "x.png", nullptr), AERIAL_ERROR_INVALID_ARGUMENT);
  aerial_context_destroy(old);
}
