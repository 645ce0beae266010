#include "core/io/png_strips.hpp"

#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <new>
#include <thread>
#include <vector>

#include "core/common/bounded_file.hpp"
#include "core/common/work_counters.hpp"
#include "core/io/png_encode.hpp"

namespace aerial {
namespace {

std::uint32_t get_u32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

// The whole file, opened as every input is (a regular file within kMaxImageFileBytes, else the
// bounded open's error), or empty when it cannot be read in full (libpng then says why).
std::vector<unsigned char> read_file(const std::string& path) {
  std::vector<unsigned char> bytes;
  std::int64_t size = 0;
  std::FILE* f = open_input_file(path, "path", kMaxImageFileBytes, &size);
  if (size > 0) {
    bytes.resize(static_cast<std::size_t>(size));
    if (std::fread(bytes.data(), 1, bytes.size(), f) != bytes.size()) bytes.clear();
  }
  std::fclose(f);
  return bytes;
}

struct Chunk {
  const unsigned char* data = nullptr;
  std::uint32_t size = 0;
  char type[5] = {0};
};

// The chunk at *pos (its CRC checked), moving *pos past it; false at the end or on damage.
bool next_chunk(const std::vector<unsigned char>& file, std::size_t* pos, Chunk* c) {
  if (file.size() - *pos < 12) return false;
  const unsigned char* p = file.data() + *pos;
  c->size = get_u32(p);
  if (c->size > file.size() - *pos - 12) return false;
  std::memcpy(c->type, p + 4, 4);
  c->data = p + 8;
  const uLong crc = crc32(0L, p + 4, static_cast<uInt>(c->size + 4));
  if (get_u32(p + 8 + c->size) != crc) return false;
  *pos += 12 + static_cast<std::size_t>(c->size);
  return true;
}

struct StripTask {
  int row0 = 0, row1 = 0;          // rows [row0, row1)
  std::size_t begin = 0, end = 0;  // its bytes in the zlib stream
  uLong adler = 1;                 // of its filtered bytes
  bool ok = false;
};

// Inflates one strip and unfilters its rows into `pixels`, a few rows at a time (a buffer that
// stays in cache). Z_BLOCK returns at each block boundary, so where the strip's input ends the
// state says whether it ends on one: a strip that is not the last must, with no bit of its last
// byte left over (data_type 128), for the next strip to start a block afresh; the last must end
// the stream.
void decode_strip(const unsigned char* stream, bool last, std::size_t row_bytes, int bpp,
                  unsigned char* pixels, StripTask* t) {
  constexpr int kRowsAtATime = 8;
  const std::size_t filtered_row = row_bytes + 1;
  std::vector<unsigned char> filtered(filtered_row * kRowsAtATime);
  z_stream z{};
  if (inflateInit2(&z, -15) != Z_OK) return;
  z.next_in = const_cast<unsigned char*>(stream + t->begin);
  z.avail_in = static_cast<uInt>(t->end - t->begin);
  int rc = Z_OK;
  bool rows_ok = true;
  for (int y = t->row0; rows_ok && y < t->row1; y += kRowsAtATime) {
    const int n = std::min(kRowsAtATime, t->row1 - y);
    z.next_out = filtered.data();
    z.avail_out = static_cast<uInt>(filtered_row * n);
    while (rc == Z_OK && z.avail_out > 0) rc = inflate(&z, Z_BLOCK);
    if (z.avail_out > 0) rows_ok = false;
    t->adler = adler32(t->adler, filtered.data(), static_cast<uInt>(filtered_row * n));
    for (int i = 0; rows_ok && i < n; ++i) {
      const unsigned char* in = filtered.data() + filtered_row * static_cast<std::size_t>(i);
      unsigned char* out = pixels + row_bytes * static_cast<std::size_t>(y + i);
      if (in[0] > 1) rows_ok = false;  // Up, Average, Paeth: they read the row above
      std::memcpy(out, in + 1, row_bytes);
      if (in[0] == 1)
        for (std::size_t k = static_cast<std::size_t>(bpp); k < row_bytes; ++k)
          out[k] = static_cast<unsigned char>(out[k] + out[k - static_cast<std::size_t>(bpp)]);
    }
  }
  // what follows the rows may only end blocks (the sync flush; the final block's end code)
  while (rows_ok && rc == Z_OK && z.avail_in > 0) rc = inflate(&z, Z_BLOCK);
  if (rows_ok && last && rc == Z_OK) rc = inflate(&z, Z_FINISH);
  const bool ended = last ? rc == Z_STREAM_END : rc == Z_OK && z.data_type == 128;
  t->ok = rows_ok && ended && z.avail_in == 0;
  inflateEnd(&z);
}

}  // namespace

bool decode_png_strips(const std::string& path, std::int64_t max_pixels, int threads,
                       OwnedImage* out) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  const std::vector<unsigned char> file = read_file(path);
  if (file.size() < 8 || std::memcmp(file.data(), kSignature, 8) != 0) return false;
  std::size_t pos = 8;
  Chunk c;
  // IHDR: 8-bit RGB (2) or RGBA (6), compression 0, filter method 0, not interlaced
  if (!next_chunk(file, &pos, &c) || std::strcmp(c.type, "IHDR") != 0 || c.size != 13) return false;
  const std::uint32_t width = get_u32(c.data), height = get_u32(c.data + 4);
  const int colour = c.data[9];
  if (width == 0 || height == 0 || width > 0x7fffffffu || height > 0x7fffffffu || c.data[8] != 8 ||
      (colour != 2 && colour != 6) || c.data[10] != 0 || c.data[11] != 0 || c.data[12] != 0)
    return false;
  if (static_cast<std::int64_t>(width) * height > max_pixels) return false;
  // aeRS: (first row, stream offset) per strip
  if (!next_chunk(file, &pos, &c) || std::strcmp(c.type, kPngRestartChunk) != 0 || c.size == 0 ||
      c.size % 8 != 0)
    return false;
  std::vector<StripTask> strips(c.size / 8);
  for (std::size_t s = 0; s < strips.size(); ++s) {
    strips[s].row0 = static_cast<int>(std::min<std::uint32_t>(get_u32(c.data + 8 * s), height));
    strips[s].begin = get_u32(c.data + 8 * s + 4);
  }
  // IDAT…, IEND, the end of the file: the zlib stream joined
  std::vector<unsigned char> stream;
  while (next_chunk(file, &pos, &c) && std::strcmp(c.type, "IDAT") == 0)
    stream.insert(stream.end(), c.data, c.data + c.size);
  if (std::strcmp(c.type, "IEND") != 0 || c.size != 0 || pos != file.size()) return false;
  // zlib header: deflate, window ≤ 32 KiB, no preset dictionary; the Adler-32 after the data
  if (stream.size() < 6 || (stream[0] & 0x0f) != 8 || (stream[0] >> 4) > 7 ||
      (stream[1] & 0x20) != 0 || ((stream[0] << 8) | stream[1]) % 31 != 0)
    return false;
  const std::size_t data_end = stream.size() - 4;
  if (strips[0].row0 != 0 || strips[0].begin != 2) return false;
  for (std::size_t s = 0; s < strips.size(); ++s) {
    const bool last = s + 1 == strips.size();
    strips[s].row1 = last ? static_cast<int>(height) : strips[s + 1].row0;
    strips[s].end = last ? data_end : strips[s + 1].begin;
    if (strips[s].row1 <= strips[s].row0 || strips[s].end <= strips[s].begin ||
        strips[s].end > data_end)
      return false;
  }

  const int channels = colour == 6 ? 4 : 3;
  const std::size_t row_bytes = static_cast<std::size_t>(width) * channels;
  for (const StripTask& t : strips)  // zlib counts a buffer's bytes in 32 bits
    if ((row_bytes + 1) * static_cast<std::size_t>(t.row1 - t.row0) > 0xffffffffu) return false;
  const PixelFormat format = channels == 4 ? PixelFormat::RGBA8 : PixelFormat::RGB8;
  OwnedImage img =
      make_owned_image(static_cast<int>(width), static_cast<int>(height), format, Transfer::Srgb);
  std::atomic<std::size_t> next{0};
  auto run = [&] {
    for (std::size_t s; (s = next.fetch_add(1)) < strips.size();) {
      try {
        decode_strip(stream.data(), s + 1 == strips.size(), row_bytes, channels, img.bytes.data(),
                     &strips[s]);
      } catch (const std::bad_alloc&) {  // the strip stays not ok: libpng decodes the file
      }
    }
  };
  std::vector<std::thread> workers;
  try {
    const int n = static_cast<int>(std::min<std::size_t>(std::max(threads, 1), strips.size()));
    for (int t = 1; t < n; ++t) workers.emplace_back(run);
  } catch (...) {
    next = strips.size();
    for (auto& w : workers) w.join();
    throw;
  }
  run();
  for (auto& w : workers) w.join();
  uLong adler = 1;
  for (const StripTask& t : strips) {
    if (!t.ok) return false;
    adler =
        adler32_combine(adler, t.adler, static_cast<z_off_t>((row_bytes + 1) * (t.row1 - t.row0)));
  }
  if (adler != get_u32(stream.data() + data_end)) return false;
  // counted once the file is taken (a file left to libpng is counted there)
  count_work(work_counters().image_decodes, 1);
  count_work(work_counters().image_bytes, static_cast<std::int64_t>(img.bytes.size()));
  *out = std::move(img);
  return true;
}

}  // namespace aerial
