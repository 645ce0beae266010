// PNG files with restart points (png_encode.hpp's aeRS chunk) are decoded on threads
// (png_strips.hpp) to the very pixels libpng decodes; a file whose chunk, strips or checksums do
// not hold is left to libpng, which decodes it, or refuses it, as it would any file.
#include "core/io/png_strips.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "core/io/image_io.hpp"
#include "core/io/png_decode.hpp"
#include "core/io/png_encode.hpp"

namespace {

std::string temp_path(const std::string& name) {
  return testing::TempDir() + "aerial_png_strips_" + std::to_string(getpid()) + "_" + name;
}

void write_bytes(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// A photograph-like image: smooth gradients with noise.
std::vector<unsigned char> test_pixels(int w, int h, int channels, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, 6.0f);
  std::vector<unsigned char> px(static_cast<std::size_t>(w) * h * channels);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c) {
        const float v = 255.0f * (c == 0   ? x / float(w)
                                  : c == 1 ? y / float(h)
                                           : 0.5f) +
                        noise(rng);
        px[(static_cast<std::size_t>(y) * w + x) * channels + c] =
            static_cast<unsigned char>(v < 0     ? 0
                                       : v > 255 ? 255
                                                 : v);
      }
  return px;
}

std::uint32_t get_u32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         p[3];
}
void put_u32(unsigned char* p, std::uint32_t v) {
  p[0] = static_cast<unsigned char>(v >> 24);
  p[1] = static_cast<unsigned char>(v >> 16);
  p[2] = static_cast<unsigned char>(v >> 8);
  p[3] = static_cast<unsigned char>(v);
}

// Byte offset of the first chunk of `type` (its length field), or 0.
std::size_t find_chunk(const std::vector<unsigned char>& png, const char* type) {
  for (std::size_t pos = 8; pos + 12 <= png.size(); pos += 12 + get_u32(&png[pos]))
    if (std::memcmp(&png[pos + 4], type, 4) == 0) return pos;
  return 0;
}

// Recomputes the CRC of the chunk at pos after its data was changed.
void fix_crc(std::vector<unsigned char>* png, std::size_t pos) {
  const std::uint32_t n = get_u32(&(*png)[pos]);
  put_u32(&(*png)[pos + 8 + n], static_cast<std::uint32_t>(crc32(0L, &(*png)[pos + 4], n + 4)));
}

struct Decoded {
  bool strips = false;  // taken by the strip decoder
  std::vector<unsigned char> pixels;
};

Decoded decode_both(const std::string& path, int threads, const std::vector<unsigned char>& want) {
  Decoded d;
  aerial::OwnedImage img;
  d.strips = aerial::decode_png_strips(path, aerial::kDefaultMaxImagePixels, threads, &img);
  if (d.strips) {
    d.pixels.assign(img.bytes.data(), img.bytes.data() + img.bytes.size());
    EXPECT_TRUE(d.pixels == want) << path << ": the strip decoder's pixels differ";
  }
  const aerial::OwnedImage by_libpng = aerial::decode_png(path, aerial::kDefaultMaxImagePixels);
  EXPECT_TRUE(std::vector<unsigned char>(by_libpng.bytes.data(),
                                         by_libpng.bytes.data() + by_libpng.bytes.size()) == want)
      << path << ": libpng's pixels differ";
  const aerial::OwnedImage loaded =
      aerial::load_image(path, aerial::kDefaultMaxImagePixels, threads);
  EXPECT_TRUE(std::vector<unsigned char>(loaded.bytes.data(),
                                         loaded.bytes.data() + loaded.bytes.size()) == want)
      << path << ": load_image's pixels differ";
  return d;
}

}  // namespace

TEST(PngStrips, DecodesWhatLibpngDecodes) {
  struct Size {
    int w, h;
  };
  for (const Size s : {Size{1, 64 * aerial::kPngMaxStrips + 7}, Size{333, 129}, Size{640, 480}}) {
    for (int channels : {3, 4}) {
      for (int level : {0, 1, 6}) {
        SCOPED_TRACE(std::to_string(s.w) + "x" + std::to_string(s.h) + ", " +
                     std::to_string(channels) + " channels, level " + std::to_string(level));
        const std::vector<unsigned char> px = test_pixels(s.w, s.h, channels, s.w + level);
        const std::string path = temp_path("image.png");
        write_bytes(path, aerial::encode_png(px.data(), s.w, s.h, channels, false, level, 3));
        for (int threads : {1, 2, 7}) EXPECT_TRUE(decode_both(path, threads, px).strips);
      }
    }
  }
}

TEST(PngStrips, FilesWithoutRestartPointsGoToLibpng) {
  // one strip (under 128 rows): no aeRS; grey and grey + alpha: not a strip decoder format
  struct Case {
    int w, h, channels;
  };
  for (const Case c : {Case{50, 127, 3}, Case{50, 300, 1}, Case{50, 300, 2}}) {
    const std::vector<unsigned char> px = test_pixels(c.w, c.h, c.channels, 9);
    const std::vector<unsigned char> png =
        aerial::encode_png(px.data(), c.w, c.h, c.channels, false, 1, 2);
    EXPECT_EQ(find_chunk(png, aerial::kPngRestartChunk) != 0, c.h >= 128) << c.h << " rows";
    const std::string path = temp_path("plain.png");
    write_bytes(path, png);
    aerial::OwnedImage img;
    EXPECT_FALSE(aerial::decode_png_strips(path, aerial::kDefaultMaxImagePixels, 2, &img));
    const aerial::OwnedImage loaded = aerial::load_image(path, aerial::kDefaultMaxImagePixels, 2);
    EXPECT_EQ(loaded.view.width, c.w);
    EXPECT_EQ(loaded.view.height, c.h);
  }
}

// A file whose restart points, layout or checksums do not hold is not taken: libpng decodes it
// (the chunk is only a hint) or refuses it with its own message.
TEST(PngStrips, DamagedFilesAreLeftToLibpng) {
  const int w = 200, h = 64 * 5;
  const std::vector<unsigned char> px = test_pixels(w, h, 3, 4);
  const std::vector<unsigned char> good = aerial::encode_png(px.data(), w, h, 3, false, 1, 2);
  const std::size_t rs = find_chunk(good, aerial::kPngRestartChunk);
  const std::size_t idat = find_chunk(good, "IDAT");
  ASSERT_GT(rs, 0u);
  ASSERT_EQ(get_u32(&good[rs]), 5u * 8u);  // five strips
  const std::string path = temp_path("damaged.png");
  auto not_taken = [&](const std::vector<unsigned char>& png, const char* what, bool libpng_reads) {
    write_bytes(path, png);
    aerial::OwnedImage img;
    EXPECT_FALSE(aerial::decode_png_strips(path, aerial::kDefaultMaxImagePixels, 2, &img)) << what;
    try {
      const aerial::OwnedImage loaded = aerial::load_image(path, aerial::kDefaultMaxImagePixels, 2);
      EXPECT_TRUE(libpng_reads) << what << ": loaded";
      EXPECT_TRUE(std::vector<unsigned char>(loaded.bytes.data(),
                                             loaded.bytes.data() + loaded.bytes.size()) == px)
          << what;
    } catch (const aerial::Error& e) {
      EXPECT_FALSE(libpng_reads) << what << ": " << e.what();
      EXPECT_EQ(e.kind(), aerial::ErrorKind::Parse) << what;
    }
  };
  {
    std::vector<unsigned char> png = good;  // strip 2 starts a byte late
    put_u32(&png[rs + 8 + 2 * 8 + 4], get_u32(&png[rs + 8 + 2 * 8 + 4]) + 1);
    fix_crc(&png, rs);
    not_taken(png, "offset one byte late", true);
  }
  {
    std::vector<unsigned char> png = good;  // strip 3 said to start a row early
    put_u32(&png[rs + 8 + 3 * 8], get_u32(&png[rs + 8 + 3 * 8]) - 1);
    fix_crc(&png, rs);
    not_taken(png, "row one early", true);
  }
  {
    std::vector<unsigned char> png = good;  // strips out of order
    std::swap_ranges(&png[rs + 8 + 8], &png[rs + 8 + 16], &png[rs + 8 + 16]);
    fix_crc(&png, rs);
    not_taken(png, "strips swapped", true);
  }
  {
    std::vector<unsigned char> png = good;  // the chunk's CRC is wrong: libpng refuses it too
    png[rs + 8] ^= 1;
    not_taken(png, "aeRS CRC", false);
  }
  {
    std::vector<unsigned char> png = good;  // a text chunk after the restart points
    const unsigned char text[] = {0, 0, 0, 3, 't', 'E', 'X', 't', 'a', 0, 'b', 0, 0, 0, 0};
    png.insert(png.begin() + static_cast<std::ptrdiff_t>(idat), text, text + sizeof text);
    fix_crc(&png, idat);
    not_taken(png, "tEXt chunk", true);
  }
  {
    std::vector<unsigned char> png = good;  // a byte of strip 1's deflate data changed
    png[idat + 8 + get_u32(&good[rs + 8 + 8 + 4]) + 40] ^= 0x55;
    fix_crc(&png, idat);
    not_taken(png, "deflate data", false);
  }
  {
    std::vector<unsigned char> png = good;  // the Adler-32 is wrong
    const std::size_t n = get_u32(&png[idat]);
    png[idat + 8 + n - 1] ^= 1;
    fix_crc(&png, idat);
    not_taken(png, "Adler-32", false);
  }
  {
    std::vector<unsigned char> png(good.begin(), good.end() - 6);  // cut inside IEND
    not_taken(png, "cut short", false);
  }
  std::remove(path.c_str());
}

TEST(PngStrips, PixelLimitIsLibpngsMessage) {
  const int w = 100, h = 200;
  const std::vector<unsigned char> px = test_pixels(w, h, 3, 2);
  const std::string path = temp_path("limit.png");
  write_bytes(path, aerial::encode_png(px.data(), w, h, 3, false, 1, 2));
  aerial::OwnedImage img;
  EXPECT_FALSE(aerial::decode_png_strips(path, w * h - 1, 2, &img));
  EXPECT_THROW(aerial::load_image(path, w * h - 1, 2), aerial::Error);
  EXPECT_TRUE(aerial::decode_png_strips(path, w * h, 2, &img));
  std::remove(path.c_str());
}
