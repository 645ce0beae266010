// PNG and JPEG through aerial_image_load / aerial_image_save: the decoders accept a file only by
// its format's signature, refuse damaged files (cut short, a bad CRC, corrupt data) with a status
// and a message naming the file, print nothing on stderr, and convert every PNG colour type to
// RGB8 or RGBA8. The odd PNG colour types are written with libpng itself.
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>
#include <zlib.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "aerial/aerial.h"
#include "tests/capi/owned_image.hpp"

namespace {

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "/aerial_codecs_" + std::to_string(getpid()) + "_" + name;
}

std::string write_file(const std::string& name, const std::string& bytes) {
  const std::string p = temp_path(name);
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A w×h RGB8 image with structure in every channel (so a file of it is many IDAT bytes long).
std::vector<unsigned char> pattern(int w, int h) {
  std::vector<unsigned char> px(static_cast<std::size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        px[(static_cast<std::size_t>(y) * w + x) * 3 + c] =
            static_cast<unsigned char>((x * 7 + y * 13 + c * 71 + x * y) & 0xFF);
  return px;
}

// Saves the pattern as `name` (PNG or JPEG by extension) and returns the file's bytes.
std::string saved(const std::string& name, int w = 96, int h = 80) {
  std::vector<unsigned char> px = pattern(w, h);
  aerial_image_view v{
      px.data(), w, h, 3 * w, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_TRANSFER_FUNCTION_SRGB};
  const std::string p = temp_path(name);
  EXPECT_EQ(aerial_image_save(p.c_str(), &v, nullptr), AERIAL_OK) << aerial_last_error();
  const std::string b = read_file(p);
  std::remove(p.c_str());
  return b;
}

// Loads `bytes` as a file named `name` and expects `status` with a message naming the file and
// holding `says`.
void expect_refused(const std::string& name, const std::string& bytes, aerial_status status,
                    const std::string& says) {
  const std::string p = write_file(name, bytes);
  TestImage img;
  const aerial_status s = img.load(p.c_str());
  const std::string msg = aerial_last_error();
  EXPECT_EQ(s, status) << name << ": " << aerial_status_name(s) << " " << msg;
  EXPECT_EQ(img.image, nullptr) << name;
  EXPECT_NE(msg.find(p), std::string::npos) << name << ": the message names no file: " << msg;
  EXPECT_NE(msg.find(says), std::string::npos) << name << ": '" << says << "' not in: " << msg;
  std::remove(p.c_str());
}

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (std::uint32_t{static_cast<unsigned char>(s[at])} << 24) |
         (std::uint32_t{static_cast<unsigned char>(s[at + 1])} << 16) |
         (std::uint32_t{static_cast<unsigned char>(s[at + 2])} << 8) |
         std::uint32_t{static_cast<unsigned char>(s[at + 3])};
}

// The offset of the first chunk of `type` (its length field).
std::size_t find_chunk(const std::string& png, const char* type) {
  for (std::size_t pos = 8; pos + 12 <= png.size(); pos += 12 + be32(png, pos))
    if (png.compare(pos + 4, 4, type) == 0) return pos;
  return std::string::npos;
}

// Files of other formats: their first bytes (a real header each; the decoders look no further).
const std::string kWebp("RIFF\x24\x00\x00\x00WEBPVP8 \x18\x00\x00\x00\x30\x01\x00\x9d\x01\x2a", 26);
const std::string kGif("GIF89a\x01\x00\x01\x00\x80\x00\x00\xff\xff\xff\x00\x00\x00,", 20);
const std::string kBmp("BM\x3a\x00\x00\x00\x00\x00\x00\x00\x36\x00\x00\x00\x28\x00", 16);

}  // namespace

TEST(ImageCodecs, OtherFormatsNamedPngOrJpegAreRefused) {
  for (const std::string& ext : {std::string("png"), std::string("jpg")}) {
    const char* expected = ext == "png" ? "not a PNG file" : "not a JPEG file";
    expect_refused("webp." + ext, kWebp, AERIAL_ERROR_UNSUPPORTED, expected);
    expect_refused("webp." + ext, kWebp, AERIAL_ERROR_UNSUPPORTED, "WebP");
    expect_refused("gif." + ext, kGif, AERIAL_ERROR_UNSUPPORTED, "GIF");
    expect_refused("bmp." + ext, kBmp, AERIAL_ERROR_UNSUPPORTED, "BMP");
    expect_refused("text." + ext, "hello, world\n", AERIAL_ERROR_PARSE, expected);
    expect_refused("empty." + ext, "", AERIAL_ERROR_PARSE, "empty");
  }
  // PNG and JPEG are not each other either: the extension names the decoder, the bytes must agree.
  expect_refused("jpeg.png", saved("j.jpg"), AERIAL_ERROR_UNSUPPORTED, "JPEG");
  expect_refused("png.jpg", saved("p.png"), AERIAL_ERROR_UNSUPPORTED, "PNG");
}

TEST(ImageCodecs, DamagedPngsAreRefused) {
  const std::string png = saved("good.png");
  {
    const std::string p = write_file("good.png", png);
    TestImage img;
    ASSERT_EQ(img.load(p.c_str()), AERIAL_OK) << aerial_last_error();
    const std::vector<unsigned char> px = pattern(96, 80);
    ASSERT_EQ(img.view.format, AERIAL_PIXEL_FORMAT_RGB8);
    EXPECT_EQ(std::vector<unsigned char>(static_cast<unsigned char*>(img.view.data),
                                         static_cast<unsigned char*>(img.view.data) + px.size()),
              px);
    std::remove(p.c_str());
  }
  const std::size_t idat = find_chunk(png, "IDAT");
  ASSERT_NE(idat, std::string::npos);
  const std::size_t idat_len = be32(png, idat);
  ASSERT_GT(idat_len, 100u);
  // cut inside the pixel data, and cut after it (no IEND)
  expect_refused("cut.png", png.substr(0, idat + 8 + idat_len / 2), AERIAL_ERROR_PARSE,
                 "truncated PNG");
  expect_refused("no_iend.png", png.substr(0, png.size() - 12), AERIAL_ERROR_PARSE,
                 "truncated PNG");
  // a bad CRC on the pixel data, and one on an ancillary chunk the decoder does not otherwise read
  std::string bad_crc = png;
  bad_crc[idat + 8 + idat_len] = static_cast<char>(bad_crc[idat + 8 + idat_len] ^ 0x01);
  expect_refused("bad_crc.png", bad_crc, AERIAL_ERROR_PARSE, "CRC");
  std::string text = png;
  text.insert(idat, std::string("\x00\x00\x00\x04tEXtab\x00"
                                "c\x00\x00\x00\x00",
                                16));
  expect_refused("bad_text_crc.png", text, AERIAL_ERROR_PARSE, "CRC");
  // a flipped bit inside the compressed pixels (the CRC made to match): zlib's checks refuse it
  std::string bad_data = png;
  bad_data[idat + 8 + idat_len / 3] = static_cast<char>(bad_data[idat + 8 + idat_len / 3] ^ 0x10);
  const std::uint32_t crc = static_cast<std::uint32_t>(
      crc32(0, reinterpret_cast<const Bytef*>(bad_data.data() + idat + 4), idat_len + 4));
  for (int i = 0; i < 4; ++i)
    bad_data[idat + 8 + idat_len + i] = static_cast<char>((crc >> (24 - 8 * i)) & 0xFF);
  expect_refused("bad_data.png", bad_data, AERIAL_ERROR_PARSE, "bad PNG");
}

TEST(ImageCodecs, DamagedJpegsAreRefused) {
  const std::string jpg = saved("good.jpg");
  {
    const std::string p = write_file("good.jpg", jpg);
    TestImage img;
    ASSERT_EQ(img.load(p.c_str()), AERIAL_OK) << aerial_last_error();
    EXPECT_EQ(img.view.width, 96);
    EXPECT_EQ(img.view.format, AERIAL_PIXEL_FORMAT_RGB8);
    std::remove(p.c_str());
  }
  expect_refused("cut.jpg", jpg.substr(0, jpg.size() / 2), AERIAL_ERROR_PARSE, "truncated JPEG");
  expect_refused("no_eoi.jpg", jpg.substr(0, jpg.size() - 2), AERIAL_ERROR_PARSE, "truncated JPEG");
  // a marker inside the entropy-coded data: libjpeg warns ("Corrupt JPEG data"), which refuses
  std::string corrupt = jpg;
  corrupt[jpg.size() / 2] = '\xFF';
  corrupt[jpg.size() / 2 + 1] = '\xD0' + 5;
  expect_refused("corrupt.jpg", corrupt, AERIAL_ERROR_PARSE, "bad JPEG");
}

// Every refusal above goes through the library's error; libpng and libjpeg print nothing.
TEST(ImageCodecs, DecodersPrintNothingOnStderr) {
  const std::string png = saved("s.png"), jpg = saved("s.jpg");
  std::string bad_crc = png;
  bad_crc[bad_crc.size() - 1] = static_cast<char>(bad_crc[bad_crc.size() - 1] ^ 0x01);  // IEND
  std::string corrupt = jpg;
  corrupt[jpg.size() / 2] = '\xFF';
  corrupt[jpg.size() / 2 + 1] = '\xD3';
  const std::vector<std::string> files = {write_file("e1.png", png.substr(0, png.size() / 2)),
                                          write_file("e2.png", bad_crc),
                                          write_file("e3.png", png.substr(0, png.size() - 12)),
                                          write_file("e4.jpg", jpg.substr(0, jpg.size() / 2)),
                                          write_file("e5.jpg", corrupt),
                                          write_file("e6.png", kWebp)};
  const std::string err_path = temp_path("stderr.txt");
  std::fflush(stderr);
  const int saved_fd = dup(2);
  ASSERT_GE(saved_fd, 0);
  std::FILE* capture = std::fopen(err_path.c_str(), "w");
  ASSERT_NE(capture, nullptr);
  ASSERT_GE(dup2(fileno(capture), 2), 0);
  std::vector<aerial_status> statuses;
  for (const std::string& f : files) {
    TestImage img;
    statuses.push_back(img.load(f.c_str()));
  }
  std::fflush(stderr);
  dup2(saved_fd, 2);
  close(saved_fd);
  std::fclose(capture);
  for (std::size_t i = 0; i < files.size(); ++i) {
    EXPECT_NE(statuses[i], AERIAL_OK) << files[i];
    std::remove(files[i].c_str());
  }
  EXPECT_EQ(read_file(err_path), "") << "the decoders wrote on stderr";
  std::remove(err_path.c_str());
}

namespace {

// Writes a PNG with libpng: `rows` hold the file's own samples (16-bit ones big-endian).
std::string write_png(const std::string& name, int w, int h, int depth, int colour,
                      const std::vector<std::vector<unsigned char>>& rows, bool interlaced = false,
                      const std::vector<png_color>& palette = {},
                      const std::vector<png_byte>& trns_alpha = {},
                      const png_color_16* trns_colour = nullptr) {
  const std::string p = temp_path(name);
  std::FILE* f = std::fopen(p.c_str(), "wb");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    ADD_FAILURE() << "libpng could not write " << name;
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    return p;
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, w, h, depth, colour,
               interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (!palette.empty()) png_set_PLTE(png, info, palette.data(), static_cast<int>(palette.size()));
  if (!trns_alpha.empty() || trns_colour)
    png_set_tRNS(png, info, trns_alpha.empty() ? nullptr : trns_alpha.data(),
                 static_cast<int>(trns_alpha.size()), trns_colour);
  png_write_info(png, info);
  std::vector<png_bytep> ptrs;
  for (const auto& r : rows) ptrs.push_back(const_cast<png_bytep>(r.data()));
  png_write_image(png, ptrs.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
  return p;
}

// Loads `path` and expects the format and the first pixel's bytes.
void expect_pixels(const std::string& path, int32_t format, const std::vector<int>& first,
                   const std::vector<int>& last) {
  TestImage img;
  ASSERT_EQ(img.load(path.c_str()), AERIAL_OK) << path << ": " << aerial_last_error();
  EXPECT_EQ(img.view.format, format) << path;
  const int ch = format == AERIAL_PIXEL_FORMAT_RGBA8 ? 4 : 3;
  ASSERT_EQ(static_cast<int>(first.size()), ch);
  const auto* px = static_cast<const unsigned char*>(img.view.data);
  const std::size_t end = static_cast<std::size_t>(img.view.stride_bytes) * (img.view.height - 1) +
                          static_cast<std::size_t>(img.view.width - 1) * ch;
  for (int c = 0; c < ch; ++c) {
    EXPECT_EQ(px[c], first[static_cast<std::size_t>(c)]) << path << " first pixel, channel " << c;
    EXPECT_EQ(px[end + c], last[static_cast<std::size_t>(c)])
        << path << " last pixel, channel " << c;
  }
  std::remove(path.c_str());
}

}  // namespace

// Palette, grey (1 and 8 bits), grey + alpha, 16-bit, tRNS and interlaced files all load as RGB8,
// or RGBA8 when they carry alpha.
TEST(ImageCodecs, PngColourTypesBecomeRgb8OrRgba8) {
  const int w = 9, h = 2;  // 9: a 1-bit row ends inside a byte
  auto rows = [&](int bytes_per_row, auto value) {
    std::vector<std::vector<unsigned char>> r(h, std::vector<unsigned char>(bytes_per_row));
    for (int y = 0; y < h; ++y)
      for (int i = 0; i < bytes_per_row; ++i) r[y][i] = value(y, i);
    return r;
  };
  // grey 8-bit: v → (v, v, v); last pixel (x 8, y 1) = 10 + 8 + 100
  expect_pixels(write_png("g8.png", w, h, 8, PNG_COLOR_TYPE_GRAY,
                          rows(w, [](int y, int i) { return 10 + i + 100 * y; })),
                AERIAL_PIXEL_FORMAT_RGB8, {10, 10, 10}, {118, 118, 118});
  // grey 1-bit: bits 1 0 1 0 ... → 255 / 0
  expect_pixels(write_png("g1.png", w, h, 1, PNG_COLOR_TYPE_GRAY,
                          rows(2, [](int, int i) { return i == 0 ? 0xAA : 0x80; })),
                AERIAL_PIXEL_FORMAT_RGB8, {255, 255, 255}, {255, 255, 255});
  // grey + alpha
  expect_pixels(write_png("ga.png", w, h, 8, PNG_COLOR_TYPE_GRAY_ALPHA,
                          rows(2 * w, [](int, int i) { return i % 2 ? 200 : 30 + i; })),
                AERIAL_PIXEL_FORMAT_RGBA8, {30, 30, 30, 200}, {46, 46, 46, 200});
  // 16-bit RGB: v16 → round(v16·255/65535): R 0x1234 = 4660 → 18, G 0x1280 = 4736 → 18,
  // B 0xFF80 = 65408 → 255 (254.506 rounded)
  expect_pixels(write_png("rgb16.png", w, h, 16, PNG_COLOR_TYPE_RGB,
                          rows(6 * w,
                               [](int, int i) {
                                 return i % 2 ? (i % 6 < 3 ? 0x34 : 0x80)
                                              : (i % 6 < 3 ? 0x12 : 0xFF);
                               })),
                AERIAL_PIXEL_FORMAT_RGB8, {18, 18, 255}, {18, 18, 255});
  // a palette, without and with tRNS alpha
  const std::vector<png_color> pal = {{1, 2, 3}, {250, 128, 7}};
  auto index_rows = rows(w, [](int y, int i) { return (i + y) % 2; });
  expect_pixels(write_png("pal.png", w, h, 8, PNG_COLOR_TYPE_PALETTE, index_rows, false, pal),
                AERIAL_PIXEL_FORMAT_RGB8, {1, 2, 3}, {250, 128, 7});
  expect_pixels(
      write_png("pal_trns.png", w, h, 8, PNG_COLOR_TYPE_PALETTE, index_rows, false, pal, {77}),
      AERIAL_PIXEL_FORMAT_RGBA8, {1, 2, 3, 77}, {250, 128, 7, 255});
  // RGB with a tRNS colour key: that colour gets alpha 0, the others 255
  png_color_16 key{};
  key.red = 5;
  key.green = 6;
  key.blue = 7;
  expect_pixels(write_png("rgb_trns.png", w, h, 8, PNG_COLOR_TYPE_RGB,
                          rows(3 * w, [](int y, int i) { return y == 0 ? 5 + i % 3 : 9; }), false,
                          {}, {}, &key),
                AERIAL_PIXEL_FORMAT_RGBA8, {5, 6, 7, 0}, {9, 9, 9, 255});
  // interlaced (Adam7) RGBA
  expect_pixels(
      write_png("adam7.png", w, h, 8, PNG_COLOR_TYPE_RGB_ALPHA,
                rows(4 * w, [](int y, int i) { return (i * 5 + y * 3) & 0xFF; }), true),
      AERIAL_PIXEL_FORMAT_RGBA8, {0, 5, 10, 15},
      {(32 * 5 + 3) & 0xFF, (33 * 5 + 3) & 0xFF, (34 * 5 + 3) & 0xFF, (35 * 5 + 3) & 0xFF});
}

// What the encoders write, the decoders read back: PNG exactly, on one thread and on several (the
// strip encoder), from RGB, BGR, RGBA and grey views; JPEG within its loss.
TEST(ImageCodecs, EncodersRoundTrip) {
  const int w = 150, h = 300;  // tall enough for several 64-row strips
  std::vector<unsigned char> rgb = pattern(w, h);
  std::vector<unsigned char> bgr(rgb.size());
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    bgr[i] = rgb[i + 2];
    bgr[i + 1] = rgb[i + 1];
    bgr[i + 2] = rgb[i];
  }
  aerial_image_save_options o;
  ASSERT_EQ(aerial_image_save_options_defaults(&o), AERIAL_OK);
  for (int threads : {1, 4}) {
    o.thread_count = threads;
    for (int as_bgr : {0, 1}) {
      aerial_image_view v{as_bgr ? bgr.data() : rgb.data(),
                          w,
                          h,
                          3 * w,
                          as_bgr ? AERIAL_PIXEL_FORMAT_BGR8 : AERIAL_PIXEL_FORMAT_RGB8,
                          AERIAL_TRANSFER_FUNCTION_SRGB};
      const std::string p = temp_path("rt.png");
      ASSERT_EQ(aerial_image_save(p.c_str(), &v, &o), AERIAL_OK) << aerial_last_error();
      TestImage img;
      ASSERT_EQ(img.load(p.c_str()), AERIAL_OK) << aerial_last_error();
      ASSERT_EQ(img.view.format, AERIAL_PIXEL_FORMAT_RGB8);
      const auto* got = static_cast<const unsigned char*>(img.view.data);
      EXPECT_EQ(std::vector<unsigned char>(got, got + rgb.size()), rgb)
          << threads << " threads, bgr " << as_bgr;
      std::remove(p.c_str());
    }
  }
  // JPEG at quality 95 on a smooth gradient (channels 30 levels apart, so a swap shows)
  std::vector<unsigned char> smooth(rgb.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        smooth[(static_cast<std::size_t>(y) * w + x) * 3 + c] =
            static_cast<unsigned char>(x / 2 + y / 4 + 30 * c);
  o.jpeg_quality = 95;
  aerial_image_view v{
      smooth.data(), w, h, 3 * w, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_TRANSFER_FUNCTION_SRGB};
  const std::string p = temp_path("rt.jpg");
  ASSERT_EQ(aerial_image_save(p.c_str(), &v, &o), AERIAL_OK) << aerial_last_error();
  TestImage img;
  ASSERT_EQ(img.load(p.c_str()), AERIAL_OK) << aerial_last_error();
  ASSERT_EQ(img.view.width, w);
  ASSERT_EQ(img.view.height, h);
  const auto* got = static_cast<const unsigned char*>(img.view.data);
  double sum = 0;
  for (std::size_t i = 0; i < smooth.size(); ++i) sum += std::abs(int{got[i]} - int{smooth[i]});
  const double mean_abs_error = sum / static_cast<double>(smooth.size());
  std::printf("JPEG quality 95, smooth gradient: mean |error| %.3f levels\n", mean_abs_error);
  // Quality 95 keeps a gradient within about a level on average (chroma subsampling and
  // quantisation); swapped channels or rows would be off by tens of levels.
  const double kMaxMeanAbsError = 2.0;
  EXPECT_LT(mean_abs_error, kMaxMeanAbsError);
  std::remove(p.c_str());
}
