#include "core/io/exr.hpp"

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFloatAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStdIO.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>
#include <OpenEXR/ImfVersion.h>
#include <OpenEXR/ImfXdr.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <mutex>
#include <new>
#include <thread>
#include <vector>

#include "core/common/bounded_file.hpp"
#include "core/common/error.hpp"
#include "core/common/work_counters.hpp"
#include "core/io/file_write.hpp"
#include "core/io/image_limits.hpp"

namespace aerial {
namespace {

// An Imf::OStream into one growing malloc'd block. OpenEXR writes the file front to back, seeks
// back once to fill in the line offset table and forward again; a reserve of the uncompressed size
// keeps an uncompressed file from ever being moved, and bytes() hands the block over without the
// copy that std::ostringstream::str() makes.
class MemoryOStream : public Imf::OStream {
 public:
  explicit MemoryOStream(std::size_t reserve) : Imf::OStream("memory") { grow(reserve); }
  void write(const char c[], int n) override {
    std::memcpy(extend(static_cast<std::size_t>(n)), c, static_cast<std::size_t>(n));
  }
  // n more bytes at the position, for the caller to fill; the position moves past them.
  unsigned char* extend(std::size_t n) {
    const std::size_t at = pos_, end = pos_ + n;
    if (end > bytes_.size()) grow(std::max(end, bytes_.size() + bytes_.size() / 2));
    pos_ = end;
    size_ = std::max(size_, end);
    return bytes_.data() + at;
  }
  uint64_t tellp() override { return pos_; }
  void seekp(uint64_t pos) override { pos_ = static_cast<std::size_t>(pos); }
  const unsigned char* data() const { return bytes_.data(); }
  std::size_t size() const { return size_; }

 private:
  void grow(std::size_t n) {
    void* p = std::realloc(bytes_.release(), n == 0 ? 1 : n);
    if (!p) throw std::bad_alloc();
    advise_huge_pages(p, n);
    bytes_ = MallocBytes::adopt(p, n);
  }
  MallocBytes bytes_;
  std::size_t pos_ = 0, size_ = 0;
};

Imf::Compression to_imf(ExrCompression c) {
  switch (c) {
    case ExrCompression::None:
      return Imf::NO_COMPRESSION;
    case ExrCompression::Rle:
      return Imf::RLE_COMPRESSION;
    case ExrCompression::Zips:
      return Imf::ZIPS_COMPRESSION;
    case ExrCompression::Zip:
      return Imf::ZIP_COMPRESSION;
    case ExrCompression::Piz:
      return Imf::PIZ_COMPRESSION;
  }
  fail(ErrorKind::InvalidArgument, "exr_compression = ", static_cast<int>(c),
       ": expected 0 (none), 1 (rle), 2 (zips), 3 (zip) or 4 (piz)");
}

// Encodes into memory, then hands the bytes to write_file_replace: the target is replaced only
// once the whole file is on disk. raw_bytes: the pixels' uncompressed size (the buffer's reserve).
// fill(header, frame_buffer) adds the channels and slices; uncompressed(os, header), for
// ExrCompression::None, may write the whole file itself and return true.
template <typename Fill, typename Uncompressed>
void write_exr(const std::string& path, int width, int height, std::size_t raw_bytes,
               ExrCompression compression, int thread_count, Fill&& fill,
               Uncompressed&& uncompressed) {
  const Imf::Compression imf_compression = to_imf(compression);
  const int file_threads = exr_file_threads(thread_count);
  // Scanline blocks carry an 8-byte header and the offset table 8 bytes per block; 64 KiB covers
  // the header and its attributes.
  std::unique_ptr<MemoryOStream> os;
  try {
    os = std::make_unique<MemoryOStream>(raw_bytes + 16 * static_cast<std::size_t>(height) +
                                         (64u << 10));
    Imf::Header header(width, height);
    header.compression() = imf_compression;
    Imf::FrameBuffer fb;
    fill(header, fb);
    if (imf_compression != Imf::NO_COMPRESSION || !uncompressed(*os, header)) {
      Imf::OutputFile file(*os, header, file_threads);
      file.setFrameBuffer(fb);
      file.writePixels(height);
      // the destructor writes the line offset table
    }
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    fail(ErrorKind::Io, "path '", path_excerpt(path), "': encoding EXR failed: ", e.what());
  }
  write_file_replace(path, os->data(), os->size());
}

// The channels read as the image, by name (exr.hpp): R, G, B (and A); else Z; else Y; else the
// file's one channel when it is not A. Anything else is refused as ambiguous, naming the channels.
std::vector<std::string> exr_image_channels(const std::string& path, const Imf::ChannelList& ch) {
  if (ch.findChannel("R") && ch.findChannel("G") && ch.findChannel("B")) {
    std::vector<std::string> names = {"R", "G", "B"};
    if (ch.findChannel("A")) names.push_back("A");
    return names;
  }
  for (const char* single : {"Z", "Y"})
    if (ch.findChannel(single)) return {single};
  std::vector<std::string> all;
  std::string listed;
  for (auto it = ch.begin(); it != ch.end(); ++it) {
    all.emplace_back(it.name());
    if (all.size() <= 8) listed += (all.size() > 1 ? ", " : "") + excerpt(it.name());
  }
  if (all.size() > 8) listed += ", … (" + std::to_string(all.size()) + " channels)";
  if (all.empty()) fail(ErrorKind::Parse, "path '", path_excerpt(path), "': EXR has no channels");
  if (all.size() == 1 && all[0] != "A") return all;
  fail(ErrorKind::Parse, "path '", path_excerpt(path), "': EXR channels ", listed,
       ": no image channel by name (aerial reads R, G, B with an optional A; else Z (depth); else "
       "Y; else a file's one channel other than A)");
}

// Runs body(first, last) on [0, n) split into `threads` contiguous ranges, the first range in the
// calling thread; rethrows the first range's exception, if any.
template <typename Body>
void parallel_ranges(std::int64_t n, int threads, Body&& body) {
  const int parts = static_cast<int>(std::max<std::int64_t>(1, std::min<std::int64_t>(threads, n)));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(parts));
  auto run = [&](int p) {
    try {
      body(n * p / parts, n * (p + 1) / parts);
    } catch (...) {
      errors[static_cast<std::size_t>(p)] = std::current_exception();
    }
  };
  std::vector<std::thread> workers;
  try {
    for (int p = 1; p < parts; ++p) workers.emplace_back(run, p);
  } catch (...) {
    for (auto& w : workers) w.join();
    throw;
  }
  run(0);
  for (auto& w : workers) w.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

int worker_count(int thread_count) {
  return thread_count > 0 ? thread_count
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// The layout of an uncompressed scanline file (the OpenEXR file layout document): the magic number
// and version, the header, a table of one 64-bit offset per line, then per line a block: its y
// (int32), its byte count (int32) and each channel's row in turn, channels sorted by name, values
// little-endian. Imf::InputFile and Imf::OutputFile convert such rows one value at a time, the
// bulk of an uncompressed read or write; the two functions below copy whole rows instead.
constexpr bool kLittleEndian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

// Writes the uncompressed file of `header` (its channels: `channels` FLOAT ones) from interleaved
// rows into os, on `threads` threads.
void encode_uncompressed_float(MemoryOStream& os, const Imf::Header& header, int width, int height,
                               int channels, const float* pixels, std::size_t row_stride_floats,
                               int threads) {
  header.sanityCheck();
  Imf::Xdr::write<Imf::StreamIO>(os, Imf::MAGIC);
  Imf::Xdr::write<Imf::StreamIO>(os, Imf::EXR_VERSION);
  header.writeTo(os);
  // The interleaved position of each channel, in the file's (sorted) channel order.
  std::vector<int> source;
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
    static const char* kNames[4] = {"R", "G", "B", "A"};
    int c = 0;
    while (c < 4 && std::strcmp(kNames[c], it.name()) != 0) ++c;
    source.push_back(channels == 1 ? 0 : c);
  }
  const std::size_t row_bytes = static_cast<std::size_t>(width) * sizeof(float);
  const std::size_t block_bytes = 8 + row_bytes * static_cast<std::size_t>(channels);
  const std::uint64_t first_block = os.tellp() + 8 * static_cast<std::uint64_t>(height);
  const int min_y = header.dataWindow().min.y;
  for (int y = 0; y < height; ++y)
    Imf::Xdr::write<Imf::StreamIO>(os, first_block + block_bytes * static_cast<std::uint64_t>(y));
  unsigned char* blocks = os.extend(block_bytes * static_cast<std::size_t>(height));
  parallel_ranges(height, threads, [&](std::int64_t y0, std::int64_t y1) {
    for (std::int64_t y = y0; y < y1; ++y) {
      unsigned char* block = blocks + block_bytes * static_cast<std::size_t>(y);
      const std::int32_t block_y = static_cast<std::int32_t>(min_y + y);
      const std::int32_t data_bytes = static_cast<std::int32_t>(block_bytes - 8);
      std::memcpy(block, &block_y, 4);
      std::memcpy(block + 4, &data_bytes, 4);
      const float* row = pixels + row_stride_floats * static_cast<std::size_t>(y);
      for (int k = 0; k < channels; ++k) {
        float* out = reinterpret_cast<float*>(block + 8 + row_bytes * static_cast<std::size_t>(k));
        const int c = source[static_cast<std::size_t>(k)];
        if (channels == 1) {
          std::memcpy(out, row, row_bytes);
          continue;
        }
        for (int x = 0; x < width; ++x)
          std::memcpy(out + x, row + static_cast<std::size_t>(x) * channels + c, sizeof(float));
      }
    }
  });
}

// Reads the `names` channels of an uncompressed scanline file into interleaved rows (`pixels`,
// w×h, rows packed) straight from its raw line blocks, on `threads` threads. False, with nothing
// read, for a file this does not cover: a compressed or tiled one, one with a subsampled channel,
// or one whose channels to read are not all FLOAT.
bool read_uncompressed_float(const Imf::InputFile& file, const std::vector<std::string>& names,
                             std::int64_t w, std::int64_t h, float* pixels, int threads) {
  const Imf::Header& header = file.header();
  if (!kLittleEndian || header.compression() != Imf::NO_COMPRESSION || header.hasTileDescription())
    return false;
  const std::size_t channels = names.size();
  std::vector<std::size_t> offset(channels);  // of each channel's row in a block's data
  std::size_t data_bytes = 0;
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
    const Imf::Channel& ch = it.channel();
    if (ch.xSampling != 1 || ch.ySampling != 1) return false;
    for (std::size_t c = 0; c < channels; ++c)
      if (names[c] == it.name()) {
        if (ch.type != Imf::FLOAT) return false;
        offset[c] = data_bytes;
      }
    data_bytes += static_cast<std::size_t>(w) * (ch.type == Imf::HALF ? 2 : 4);
  }
  const int min_y = header.dataWindow().min.y;
  parallel_ranges(h, threads, [&](std::int64_t y0, std::int64_t y1) {
    std::vector<char> block(data_bytes);
    for (std::int64_t y = y0; y < y1; ++y) {
      int size = static_cast<int>(data_bytes);
      file.rawPixelDataToBuffer(static_cast<int>(min_y + y), block.data(), size);
      if (static_cast<std::size_t>(size) != data_bytes)
        fail(ErrorKind::Parse, "path '", file.fileName(), "': EXR line ", min_y + y, " holds ",
             size, " bytes; an uncompressed line of this header holds ", data_bytes);
      float* row = pixels + static_cast<std::size_t>(w) * channels * static_cast<std::size_t>(y);
      for (std::size_t c = 0; c < channels; ++c) {
        const char* in = block.data() + offset[c];
        if (channels == 1) {
          std::memcpy(row, in, static_cast<std::size_t>(w) * sizeof(float));
          continue;
        }
        for (std::int64_t x = 0; x < w; ++x)
          std::memcpy(row + static_cast<std::size_t>(x) * channels + c, in + 4 * x, sizeof(float));
      }
    }
  });
  return true;
}

}  // namespace

int exr_file_threads(int thread_count) {
  if (thread_count < 0)
    fail(ErrorKind::InvalidArgument, "thread_count = ", thread_count,
         ": expected 0 (all cores) or more");
  int n = thread_count;
  if (n == 0) n = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (n <= 1) return 0;
  // Grown, never shrunk, and only as far as asked (exr.hpp). setGlobalThreadCount is not called
  // from two of our threads at once; OpenEXR itself makes the change safe for files in flight.
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  if (Imf::globalThreadCount() < n) Imf::setGlobalThreadCount(n);
  return n;
}

void write_exr_rgba(const std::string& path, int width, int height, const void* texels, bool half,
                    const ExrAttributes* attributes, int thread_count) {
  const std::size_t raw = static_cast<std::size_t>(width) * height * 4 * (half ? 2 : 4);
  write_exr(
      path, width, height, raw, ExrCompression::Zip, thread_count,
      [&](Imf::Header& header, Imf::FrameBuffer& fb) {
        if (attributes) {
          for (const auto& [n, v] : attributes->strings) header.insert(n, Imf::StringAttribute(v));
          for (const auto& [n, v] : attributes->floats) header.insert(n, Imf::FloatAttribute(v));
          for (const auto& [n, v] : attributes->ints) header.insert(n, Imf::IntAttribute(v));
        }
        const Imf::PixelType type = half ? Imf::HALF : Imf::FLOAT;
        const char* names[4] = {"R", "G", "B", "A"};
        for (const char* n : names) header.channels().insert(n, Imf::Channel(type));
        const std::size_t bytes = half ? sizeof(Imath::half) : sizeof(float);
        char* base = static_cast<char*>(const_cast<void*>(texels));
        for (int c = 0; c < 4; ++c)
          fb.insert(names[c], Imf::Slice(type, base + c * bytes, 4 * bytes, 4 * bytes * width));
      },
      [](MemoryOStream&, const Imf::Header&) { return false; });
}

void write_exr_float(const std::string& path, int width, int height, int channels,
                     const float* pixels, std::size_t row_stride_floats, ExrCompression compression,
                     int thread_count) {
  const std::size_t raw = static_cast<std::size_t>(width) * height * channels * sizeof(float);
  write_exr(
      path, width, height, raw, compression, thread_count,
      [&](Imf::Header& header, Imf::FrameBuffer& fb) {
        static const char* rgba[4] = {"R", "G", "B", "A"};
        static const char* y[1] = {"Y"};
        const char** names = channels == 1 ? y : rgba;
        for (int c = 0; c < channels; ++c)
          header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
        char* base = reinterpret_cast<char*>(const_cast<float*>(pixels));
        for (int c = 0; c < channels; ++c)
          fb.insert(names[c],
                    Imf::Slice(Imf::FLOAT, base + c * sizeof(float), channels * sizeof(float),
                               row_stride_floats * sizeof(float)));
      },
      [&](MemoryOStream& os, const Imf::Header& header) {
        if (!kLittleEndian) return false;
        encode_uncompressed_float(os, header, width, height, channels, pixels, row_stride_floats,
                                  worker_count(thread_count));
        return true;
      });
}

OwnedImage read_exr(const std::string& path, std::int64_t max_pixels, int thread_count) {
  std::fclose(open_input_file(path, "path", kMaxImageFileBytes));  // a regular file, capped
  try {
    check_exr_header_pixels(path, max_pixels);
    count_work(work_counters().image_decodes, 1);
    Imf::InputFile file(path.c_str(), exr_file_threads(thread_count));
    const Imath::Box2i dw = file.header().dataWindow();
    // In 64 bits: max − min + 1 overflows an int for a hostile window (min = −2^31, max = 2^31 −
    // 1).
    const std::int64_t w = static_cast<std::int64_t>(dw.max.x) - dw.min.x + 1;
    const std::int64_t h = static_cast<std::int64_t>(dw.max.y) - dw.min.y + 1;
    if (w <= 0 || h <= 0 || w > 65536 || h > 65536)
      fail(ErrorKind::Parse, "path '", path_excerpt(path), "': EXR data window ", w, "x", h,
           " unsupported (width and height must be in [1, 65536])");
    check_image_pixels(path, w, h, max_pixels);
    const Imf::ChannelList& ch = file.header().channels();
    const std::vector<std::string> names = exr_image_channels(path, ch);
    const int channels = static_cast<int>(names.size());
    const PixelFormat format = channels == 4   ? PixelFormat::RGBA32F
                               : channels == 3 ? PixelFormat::RGB32F
                                               : PixelFormat::R32F;
    OwnedImage img =
        make_owned_image(static_cast<int>(w), static_cast<int>(h), format, Transfer::Linear);
    count_work(work_counters().image_bytes, static_cast<std::int64_t>(img.bytes.size()));
    float* pixels = reinterpret_cast<float*>(img.bytes.data());
    if (read_uncompressed_float(file, names, w, h, pixels, worker_count(thread_count))) return img;
    Imf::FrameBuffer fb;
    const std::size_t xs = sizeof(float) * channels, ys = xs * static_cast<std::size_t>(w);
    // Slice::Make places the buffer's first pixel at the data window's origin without the
    // out-of-object pointer arithmetic of "base − min.y·ys" (a window at y = 1e9 overflowed it).
    for (int c = 0; c < channels; ++c)
      fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, pixels + c, dw, xs, ys, 1, 1, 0.0));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    return img;
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;  // out of memory, not a malformed file
  } catch (const std::exception& e) {
    fail(ErrorKind::Parse, "path '", path_excerpt(path), "': not a readable EXR file: ", e.what());
  }
}

}  // namespace aerial
