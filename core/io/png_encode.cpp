#include "core/io/png_encode.hpp"

#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <exception>
#include <new>
#include <thread>

#include "core/common/error.hpp"

namespace aerial {
namespace {

void put_u32(std::vector<unsigned char>& out, std::uint32_t v) {
  const unsigned char b[4] = {static_cast<unsigned char>(v >> 24),
                              static_cast<unsigned char>(v >> 16),
                              static_cast<unsigned char>(v >> 8), static_cast<unsigned char>(v)};
  out.insert(out.end(), b, b + 4);
}

void put_chunk(std::vector<unsigned char>& out, const char type[4], const unsigned char* data,
               std::size_t size) {
  put_u32(out, static_cast<std::uint32_t>(size));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  if (size) out.insert(out.end(), data, data + size);
  put_u32(out,
          static_cast<std::uint32_t>(crc32(0L, out.data() + start, static_cast<uInt>(size + 4))));
}

struct Strip {
  std::vector<unsigned char> deflated;
  uLong adler = 1;
  std::size_t filtered_bytes = 0;
  std::exception_ptr error;
};

// Row y filtered (Sub) into dst (row + 1 bytes: the filter type, then the residuals).
void filter_row(const unsigned char* pixels, int width, int channels, bool bgr, int y,
                unsigned char* dst) {
  const std::size_t row = static_cast<std::size_t>(width) * channels;
  const unsigned char* src = pixels + row * static_cast<std::size_t>(y);
  dst[0] = 1;  // filter type Sub
  ++dst;
  if (channels == 3 && bgr) {
    unsigned char prev[3] = {0, 0, 0};
    for (int x = 0; x < width; ++x) {
      const unsigned char* p = src + 3 * static_cast<std::size_t>(x);
      const unsigned char rgb[3] = {p[2], p[1], p[0]};
      for (int c = 0; c < 3; ++c) {
        dst[3 * static_cast<std::size_t>(x) + c] = static_cast<unsigned char>(rgb[c] - prev[c]);
        prev[c] = rgb[c];
      }
    }
  } else {
    for (int i = 0; i < channels; ++i) dst[i] = src[i];
    for (std::size_t i = static_cast<std::size_t>(channels); i < row; ++i)
      dst[i] = static_cast<unsigned char>(src[i] - src[i - channels]);
  }
}

// Rows [y0, y1) filtered and deflated as raw deflate data, a few rows at a time (a buffer that
// stays in cache; zlib keeps its own window); `last` ends the stream.
void encode_strip(const unsigned char* pixels, int width, int channels, bool bgr, int level, int y0,
                  int y1, bool last, Strip* strip) {
  constexpr int kRowsAtATime = 8;
  const std::size_t filtered_row = static_cast<std::size_t>(width) * channels + 1;
  std::vector<unsigned char> filtered(filtered_row * kRowsAtATime);
  strip->filtered_bytes = filtered_row * static_cast<std::size_t>(y1 - y0);
  z_stream z{};
  // Level 1 looks for runs only (Z_RLE: matches of one repeated byte, which the Sub filter's
  // residuals make): faster than zlib's level 1 and, on photographic content, smaller too.
  const int strategy = level == 1 ? Z_RLE : Z_DEFAULT_STRATEGY;
  if (deflateInit2(&z, level, Z_DEFLATED, -15, 8, strategy) != Z_OK) throw std::bad_alloc();
  strip->deflated.resize(deflateBound(&z, static_cast<uLong>(strip->filtered_bytes)) + 64);
  z.next_out = strip->deflated.data();
  z.avail_out = static_cast<uInt>(strip->deflated.size());
  int rc = Z_OK;
  for (int y = y0; rc == Z_OK && y < y1; y += kRowsAtATime) {
    const int n = std::min(kRowsAtATime, y1 - y);
    for (int i = 0; i < n; ++i)
      filter_row(pixels, width, channels, bgr, y + i, filtered.data() + filtered_row * i);
    z.next_in = filtered.data();
    z.avail_in = static_cast<uInt>(filtered_row * n);
    strip->adler = adler32(strip->adler, z.next_in, z.avail_in);
    rc = deflate(&z, Z_NO_FLUSH);
    if (z.avail_in != 0) rc = Z_BUF_ERROR;  // the output is deflateBound's: never full
  }
  if (rc == Z_OK) rc = deflate(&z, last ? Z_FINISH : Z_SYNC_FLUSH);
  const bool done = last ? rc == Z_STREAM_END : rc == Z_OK && z.avail_out > 0;
  strip->deflated.resize(strip->deflated.size() - z.avail_out);
  deflateEnd(&z);
  if (!done) fail(ErrorKind::Io, "PNG: deflate failed (zlib status ", rc, ")");
}

}  // namespace

std::vector<unsigned char> encode_png(const unsigned char* pixels, int width, int height,
                                      int channels, bool bgr, int level, int threads) {
  if (channels < 1 || channels > 4)
    fail(ErrorKind::InvalidArgument, channels, " channels (expected 1 to 4)");
  if (width < 1 || height < 1) fail(ErrorKind::InvalidArgument, "empty image");
  if (level < 0 || level > 9)
    fail(ErrorKind::InvalidArgument, "png_level = ", level, ": expected a zlib level 0 to 9");
  // The strips do not depend on the thread count (the file is the same on any number of threads).
  // Each is at least 64 rows: it starts with an empty 32 KiB window, which costs little
  // compression once a strip is many windows long.
  const int strips = std::max(1, std::min(kPngMaxStrips, height / 64));
  const auto first_row = [&](int s) {
    return static_cast<int>(static_cast<std::int64_t>(height) * s / strips);
  };
  std::vector<Strip> parts(static_cast<std::size_t>(strips));
  std::atomic<int> next{0};
  auto run = [&] {
    for (int s; (s = next.fetch_add(1)) < strips;) {
      try {
        encode_strip(pixels, width, channels, bgr, level, first_row(s), first_row(s + 1),
                     s == strips - 1, &parts[static_cast<std::size_t>(s)]);
      } catch (...) {
        parts[static_cast<std::size_t>(s)].error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> workers;
  try {
    for (int t = 1; t < std::min(std::max(threads, 1), strips); ++t) workers.emplace_back(run);
  } catch (...) {
    next = strips;
    for (auto& w : workers) w.join();
    throw;
  }
  run();
  for (auto& w : workers) w.join();
  for (const Strip& p : parts)
    if (p.error) std::rethrow_exception(p.error);

  std::vector<unsigned char> idat;
  std::size_t total = 6;
  for (const Strip& p : parts) total += p.deflated.size();
  idat.reserve(total);
  // zlib header: deflate, 32 KiB window, FLEVEL from the level, FCHECK making it a multiple of 31
  idat.push_back(0x78);
  idat.push_back(level <= 1 ? 0x01 : level <= 5 ? 0x5e : level == 6 ? 0x9c : 0xda);
  uLong adler = 1;
  std::vector<unsigned char> restarts;  // the aeRS chunk (png_encode.hpp)
  for (int s = 0; s < strips; ++s) {
    const Strip& p = parts[static_cast<std::size_t>(s)];
    put_u32(restarts, static_cast<std::uint32_t>(first_row(s)));
    put_u32(restarts, static_cast<std::uint32_t>(idat.size()));
    idat.insert(idat.end(), p.deflated.begin(), p.deflated.end());
    adler = adler32_combine(adler, p.adler, static_cast<z_off_t>(p.filtered_bytes));
  }
  put_u32(idat, static_cast<std::uint32_t>(adler));
  if (strips == 1 || idat.size() > 0xffffffffu) restarts.clear();  // nothing to restart at

  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static const unsigned char kColourType[5] = {0, 0, 4, 2, 6};  // by channel count
  std::vector<unsigned char> out(kSignature, kSignature + 8);
  out.reserve(idat.size() + 128);
  std::vector<unsigned char> ihdr;
  put_u32(ihdr, static_cast<std::uint32_t>(width));
  put_u32(ihdr, static_cast<std::uint32_t>(height));
  const unsigned char rest[5] = {8, kColourType[channels], 0, 0, 0};  // depth, type, deflate, …
  ihdr.insert(ihdr.end(), rest, rest + 5);
  put_chunk(out, "IHDR", ihdr.data(), ihdr.size());
  if (!restarts.empty()) put_chunk(out, kPngRestartChunk, restarts.data(), restarts.size());
  for (std::size_t pos = 0; pos < idat.size(); pos += (1u << 30))  // chunks under 2^31 bytes
    put_chunk(out, "IDAT", idat.data() + pos, std::min<std::size_t>(1u << 30, idat.size() - pos));
  put_chunk(out, "IEND", nullptr, 0);
  return out;
}

}  // namespace aerial
