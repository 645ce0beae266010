// aerial_image_save_options: every EXR compression and PNG level writes a file that loads back
// to the saved pixels exactly (all are lossless), a PNG encoded in strips on many threads decodes
// to the same pixels as one encoded on one, each field reaches the file (the compression and the
// level change its size, the JPEG quality its size and error), and bad options are refused naming
// the field.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "aerial/aerial.h"

namespace {

std::string temp_path(const char* name) {
  return "/tmp/aerial_save_options_" + std::to_string(getpid()) + "_" + name;
}

long file_size(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return -1;
  std::fseek(f, 0, SEEK_END);
  const long n = std::ftell(f);
  std::fclose(f);
  return n;
}

// Noise over a gradient, so that every compression has work to do and a wrong byte shows.
std::vector<float> float_pixels(int w, int h) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> noise(0.0f, 0.05f);
  std::vector<float> px(static_cast<std::size_t>(w) * h * 3);
  for (std::size_t i = 0; i < px.size(); ++i)
    px[i] = static_cast<float>(i % 997) / 997.0f + noise(rng);
  return px;
}

aerial_image_view view_of(void* data, int w, int h, int32_t format, int bpp, int32_t transfer) {
  aerial_image_view v;
  std::memset(&v, 0, sizeof v);
  v.data = data;
  v.width = w;
  v.height = h;
  v.stride_bytes = static_cast<int64_t>(w) * bpp;
  v.format = format;
  v.transfer = transfer;
  return v;
}

// The file loaded back (default pixel limit) into an owned image and its view.
struct Loaded {
  aerial_image* image = nullptr;
  aerial_image_view view{};
  ~Loaded() { aerial_image_destroy(image); }
};

aerial_status load(const std::string& path, Loaded* out) {
  aerial_status s = aerial_image_load(nullptr, path.c_str(), &out->image);
  if (s == AERIAL_OK) s = aerial_image_borrow(out->image, &out->view);
  return s;
}

TEST(ImageSaveOptions, DefaultsAreZipLevelOneQuality95AllCores) {
  aerial_image_save_options o;
  ASSERT_EQ(aerial_image_save_options_defaults(&o), AERIAL_OK);
  EXPECT_EQ(o.struct_size, sizeof o);
  EXPECT_EQ(o.exr_compression, AERIAL_EXR_COMPRESSION_ZIP);
  EXPECT_EQ(o.png_level, 1);
  EXPECT_EQ(o.jpeg_quality, 95);
  EXPECT_EQ(o.thread_count, 0);
}

TEST(ImageSaveOptions, CompressionNamesRoundTrip) {
  for (int32_t c = AERIAL_EXR_COMPRESSION_NONE; c <= AERIAL_EXR_COMPRESSION_PIZ; ++c) {
    const char* name = aerial_exr_compression_name(c);
    ASSERT_NE(name, nullptr) << c;
    int32_t back = -1;
    ASSERT_EQ(aerial_exr_compression_from_name(name, &back), AERIAL_OK) << name;
    EXPECT_EQ(back, c);
  }
  EXPECT_EQ(aerial_exr_compression_name(5), nullptr);
  int32_t c = 0;
  EXPECT_EQ(aerial_exr_compression_from_name("b44", &c), AERIAL_ERROR_NOT_FOUND);
}

TEST(ImageSaveOptions, EveryExrCompressionAndThreadCountIsLossless) {
  const int w = 301, h = 257;  // several 16- and 32-line blocks, a partial last one
  std::vector<float> px = float_pixels(w, h);
  const aerial_image_view v =
      view_of(px.data(), w, h, AERIAL_PIXEL_FORMAT_RGB32F, 12, AERIAL_TRANSFER_FUNCTION_LINEAR);
  const std::string path = temp_path("c.exr");
  std::vector<long> sizes;
  for (int32_t c = AERIAL_EXR_COMPRESSION_NONE; c <= AERIAL_EXR_COMPRESSION_PIZ; ++c)
    for (int32_t threads : {1, 3, 0}) {
      aerial_image_save_options o;
      aerial_image_save_options_defaults(&o);
      o.exr_compression = c;
      o.thread_count = threads;
      ASSERT_EQ(aerial_image_save(path.c_str(), &v, &o), AERIAL_OK) << aerial_last_error();
      Loaded loaded;
      ASSERT_EQ(load(path, &loaded), AERIAL_OK) << aerial_last_error();
      const aerial_image_view& back = loaded.view;
      ASSERT_EQ(back.format, AERIAL_PIXEL_FORMAT_RGB32F);
      EXPECT_EQ(std::memcmp(back.data, px.data(), px.size() * sizeof(float)), 0)
          << aerial_exr_compression_name(c) << ", " << threads << " threads";
      if (threads == 1) sizes.push_back(file_size(path));
    }
  // the compression reaches the file: NONE is the largest, each deflating one smaller
  EXPECT_GT(sizes[AERIAL_EXR_COMPRESSION_NONE], sizes[AERIAL_EXR_COMPRESSION_ZIP]);
  EXPECT_GT(sizes[AERIAL_EXR_COMPRESSION_NONE], sizes[AERIAL_EXR_COMPRESSION_PIZ]);
  std::remove(path.c_str());
}

TEST(ImageSaveOptions, PngLevelsAndStripThreadsAreLossless) {
  const int w = 203, h = 517;  // up to 8 strips of at least 64 rows
  std::vector<unsigned char> px(static_cast<std::size_t>(w) * h * 4);
  std::mt19937 rng(3);
  for (std::size_t i = 0; i < px.size(); ++i)
    px[i] = static_cast<unsigned char>((i / 4) % 251 + (rng() & 7));
  const std::string path = temp_path("p.png");
  for (int32_t format :
       {AERIAL_PIXEL_FORMAT_RGBA8, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_PIXEL_FORMAT_BGR8}) {
    const int bpp = format == AERIAL_PIXEL_FORMAT_RGBA8 ? 4 : 3;
    const aerial_image_view v =
        view_of(px.data(), w, h, format, bpp, AERIAL_TRANSFER_FUNCTION_SRGB);
    std::vector<long> sizes;
    for (int32_t level : {0, 1, 9})
      for (int32_t threads : {1, 8}) {
        aerial_image_save_options o;
        aerial_image_save_options_defaults(&o);
        o.png_level = level;
        o.thread_count = threads;
        ASSERT_EQ(aerial_image_save(path.c_str(), &v, &o), AERIAL_OK) << aerial_last_error();
        Loaded loaded;
        ASSERT_EQ(load(path, &loaded), AERIAL_OK) << aerial_last_error();
        const aerial_image_view& back = loaded.view;
        ASSERT_EQ(back.width, w);
        ASSERT_EQ(back.height, h);
        const auto* b = static_cast<const unsigned char*>(back.data);
        const int bb = back.format == AERIAL_PIXEL_FORMAT_RGBA8 ? 4 : 3;
        std::size_t wrong = 0;
        for (std::size_t p = 0; p < static_cast<std::size_t>(w) * h; ++p)
          for (int c = 0; c < bpp; ++c) {
            const int src_c = format == AERIAL_PIXEL_FORMAT_BGR8 ? 2 - c : c;  // loads as RGB
            wrong += b[p * bb + c] != px[p * bpp + src_c];
          }
        EXPECT_EQ(wrong, 0u) << "format " << format << ", level " << level << ", " << threads
                             << " threads";
        if (threads == 1) sizes.push_back(file_size(path));
      }
    // the level reaches the file: 0 stores; 1 deflates with runs only (Z_RLE), 9 with the
    // longest matches zlib finds, a different file of either size
    ASSERT_EQ(sizes.size(), 3u);
    EXPECT_GT(sizes[0], sizes[1]) << "format " << format;
    EXPECT_GT(sizes[0], sizes[2]) << "format " << format;
    EXPECT_NE(sizes[1], sizes[2]) << "format " << format;
  }
  std::remove(path.c_str());
}

TEST(ImageSaveOptions, JpegQualityReachesTheFile) {
  const int w = 160, h = 120;
  std::vector<unsigned char> px(static_cast<std::size_t>(w) * h * 3);
  std::mt19937 rng(5);
  for (std::size_t i = 0; i < px.size(); ++i)
    px[i] = static_cast<unsigned char>((i / 3) % 200 + (rng() & 31));
  const aerial_image_view v =
      view_of(px.data(), w, h, AERIAL_PIXEL_FORMAT_RGB8, 3, AERIAL_TRANSFER_FUNCTION_SRGB);
  const std::string path = temp_path("q.jpg");
  long size[2];
  double mean_abs_error[2];
  const int32_t qualities[2] = {20, 100};
  for (int k = 0; k < 2; ++k) {
    aerial_image_save_options o;
    aerial_image_save_options_defaults(&o);
    o.jpeg_quality = qualities[k];
    ASSERT_EQ(aerial_image_save(path.c_str(), &v, &o), AERIAL_OK) << aerial_last_error();
    size[k] = file_size(path);
    Loaded loaded;
    ASSERT_EQ(load(path, &loaded), AERIAL_OK) << aerial_last_error();
    ASSERT_EQ(loaded.view.format, AERIAL_PIXEL_FORMAT_RGB8);
    const auto* b = static_cast<const unsigned char*>(loaded.view.data);
    double sum = 0;
    for (std::size_t i = 0; i < px.size(); ++i) sum += std::abs(int{b[i]} - int{px[i]});
    mean_abs_error[k] = sum / static_cast<double>(px.size());
  }
  EXPECT_LT(size[0], size[1]);
  EXPECT_GT(mean_abs_error[0], mean_abs_error[1]);
  std::remove(path.c_str());
}

TEST(ImageSaveOptions, BadOptionsAreRefusedNamingTheField) {
  float px[3] = {0.5f, 0.5f, 0.5f};
  const aerial_image_view v =
      view_of(px, 1, 1, AERIAL_PIXEL_FORMAT_RGB32F, 12, AERIAL_TRANSFER_FUNCTION_LINEAR);
  const std::string path = temp_path("bad.exr");
  struct Case {
    const char* field;
    void (*set)(aerial_image_save_options*);
  } cases[] = {
      {"exr_compression", [](aerial_image_save_options* o) { o->exr_compression = 5; }},
      {"png_level", [](aerial_image_save_options* o) { o->png_level = 10; }},
      {"png_level", [](aerial_image_save_options* o) { o->png_level = -1; }},
      {"jpeg_quality", [](aerial_image_save_options* o) { o->jpeg_quality = 0; }},
      {"thread_count", [](aerial_image_save_options* o) { o->thread_count = -2; }},
      {"struct_size", [](aerial_image_save_options* o) { o->struct_size = 0; }},
  };
  for (const Case& c : cases) {
    aerial_image_save_options o;
    aerial_image_save_options_defaults(&o);
    c.set(&o);
    EXPECT_EQ(aerial_image_save(path.c_str(), &v, &o), AERIAL_ERROR_INVALID_ARGUMENT) << c.field;
    EXPECT_NE(std::strstr(aerial_last_error(), c.field), nullptr) << aerial_last_error();
    EXPECT_NE(access(path.c_str(), F_OK), 0) << c.field << ": a file was written";
  }
  EXPECT_EQ(aerial_image_save(path.c_str(), &v, nullptr), AERIAL_OK) << aerial_last_error();
  std::remove(path.c_str());
}

}  // namespace
