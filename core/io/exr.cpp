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

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <mutex>
#include <new>
#include <thread>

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
    const std::size_t end = pos_ + static_cast<std::size_t>(n);
    if (end > bytes_.size()) grow(std::max(end, bytes_.size() + bytes_.size() / 2));
    std::memcpy(bytes_.data() + pos_, c, static_cast<std::size_t>(n));
    pos_ = end;
    size_ = std::max(size_, end);
  }
  uint64_t tellp() override { return pos_; }
  void seekp(uint64_t pos) override { pos_ = static_cast<std::size_t>(pos); }
  const unsigned char* data() const { return bytes_.data(); }
  std::size_t size() const { return size_; }

 private:
  void grow(std::size_t n) {
    void* p = std::realloc(bytes_.release(), n == 0 ? 1 : n);
    if (!p) throw std::bad_alloc();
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
template <typename Fill>
void write_exr(const std::string& path, int width, int height, std::size_t raw_bytes,
               ExrCompression compression, int thread_count, Fill&& fill) {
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
    Imf::OutputFile file(*os, header, file_threads);
    file.setFrameBuffer(fb);
    file.writePixels(height);
    // the destructor writes the line offset table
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
  write_exr(path, width, height, raw, ExrCompression::Zip, thread_count,
            [&](Imf::Header& header, Imf::FrameBuffer& fb) {
              if (attributes) {
                for (const auto& [n, v] : attributes->strings)
                  header.insert(n, Imf::StringAttribute(v));
                for (const auto& [n, v] : attributes->floats)
                  header.insert(n, Imf::FloatAttribute(v));
                for (const auto& [n, v] : attributes->ints) header.insert(n, Imf::IntAttribute(v));
              }
              const Imf::PixelType type = half ? Imf::HALF : Imf::FLOAT;
              const char* names[4] = {"R", "G", "B", "A"};
              for (const char* n : names) header.channels().insert(n, Imf::Channel(type));
              const std::size_t bytes = half ? sizeof(Imath::half) : sizeof(float);
              char* base = static_cast<char*>(const_cast<void*>(texels));
              for (int c = 0; c < 4; ++c)
                fb.insert(names[c],
                          Imf::Slice(type, base + c * bytes, 4 * bytes, 4 * bytes * width));
            });
}

void write_exr_float(const std::string& path, int width, int height, int channels,
                     const float* pixels, std::size_t row_stride_floats, ExrCompression compression,
                     int thread_count) {
  const std::size_t raw = static_cast<std::size_t>(width) * height * channels * sizeof(float);
  write_exr(path, width, height, raw, compression, thread_count,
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
