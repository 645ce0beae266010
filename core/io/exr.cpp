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

#include <cstdio>
#include <exception>

#include "core/common/error.hpp"
#include "core/common/work_counters.hpp"
#include "core/io/file_write.hpp"
#include "core/io/image_limits.hpp"

namespace aerial {
namespace {

// Encodes into memory (OpenEXR's std::ostringstream stream), then hands the bytes to
// write_file_replace: the target is replaced only once the whole file is on disk.
template <typename Fill>
void write_exr(const std::string& path, int width, int height, Fill&& fill) {
  std::string bytes;
  try {
    Imf::StdOSStream os;
    {
      Imf::Header header(width, height);
      Imf::FrameBuffer fb;
      fill(header, fb);
      Imf::OutputFile file(os, header);
      file.setFrameBuffer(fb);
      file.writePixels(height);
    }  // the destructor writes the line offset table
    bytes = os.str();
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    fail(ErrorKind::Io, "path '", path, "': encoding EXR failed: ", e.what());
  }
  write_file_replace(path, bytes.data(), bytes.size());
}

}  // namespace

void write_exr_rgba(const std::string& path, int width, int height, const void* texels, bool half,
                    const ExrAttributes* attributes) {
  write_exr(path, width, height, [&](Imf::Header& header, Imf::FrameBuffer& fb) {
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
  });
}

void write_exr_float(const std::string& path, int width, int height, int channels,
                     const float* pixels, std::size_t row_stride_floats) {
  write_exr(path, width, height, [&](Imf::Header& header, Imf::FrameBuffer& fb) {
    static const char* rgba[4] = {"R", "G", "B", "A"};
    static const char* y[1] = {"Y"};
    const char** names = channels == 1 ? y : rgba;
    for (int c = 0; c < channels; ++c) header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
    char* base = reinterpret_cast<char*>(const_cast<float*>(pixels));
    for (int c = 0; c < channels; ++c)
      fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), channels * sizeof(float),
                                     row_stride_floats * sizeof(float)));
  });
}

OwnedImage read_exr(const std::string& path, std::int64_t max_pixels) {
  {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) fail(ErrorKind::Io, "path '", path, "': cannot open for reading");
    std::fclose(f);
  }
  try {
    check_exr_header_pixels(path, max_pixels);
    count_work(work_counters().image_decodes, 1);
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    // In 64 bits: max − min + 1 overflows an int for a hostile window (min = −2^31, max = 2^31 −
    // 1).
    const std::int64_t w = static_cast<std::int64_t>(dw.max.x) - dw.min.x + 1;
    const std::int64_t h = static_cast<std::int64_t>(dw.max.y) - dw.min.y + 1;
    if (w <= 0 || h <= 0 || w > 65536 || h > 65536)
      fail(ErrorKind::Parse, "path '", path, "': EXR data window ", w, "x", h,
           " unsupported (width and height must be in [1, 65536])");
    check_image_pixels(path, w, h, max_pixels);
    const Imf::ChannelList& ch = file.header().channels();
    std::vector<std::string> names;
    if (ch.findChannel("R") && ch.findChannel("G") && ch.findChannel("B")) {
      names = {"R", "G", "B"};
      if (ch.findChannel("A")) names.push_back("A");
    } else {
      for (auto it = ch.begin(); it != ch.end(); ++it) {
        names.push_back(it.name());
        break;
      }
    }
    if (names.empty()) fail(ErrorKind::Parse, "path '", path, "': EXR has no channels");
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
  } catch (const std::exception& e) {
    fail(ErrorKind::Parse, "path '", path, "': not a readable EXR file: ", e.what());
  }
}

}  // namespace aerial
