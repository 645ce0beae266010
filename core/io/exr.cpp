#include "core/io/exr.hpp"

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>

#include <cstdio>
#include <exception>

#include "core/common/error.hpp"

namespace aerial {
namespace {

void check_writable(const std::string& path) {
  // OpenEXR's own message for an unwritable path is long; probe first for a clear one.
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) fail(ErrorKind::Io, "path '", path, "': cannot open for writing");
  std::fclose(f);
}

}  // namespace

void write_exr_rgba(const std::string& path, int width, int height, const void* texels, bool half) {
  check_writable(path);
  try {
    Imf::Header header(width, height);
    const Imf::PixelType type = half ? Imf::HALF : Imf::FLOAT;
    const char* names[4] = {"R", "G", "B", "A"};
    for (const char* n : names) header.channels().insert(n, Imf::Channel(type));
    Imf::OutputFile file(path.c_str(), header);
    Imf::FrameBuffer fb;
    const std::size_t bytes = half ? sizeof(Imath::half) : sizeof(float);
    char* base = static_cast<char*>(const_cast<void*>(texels));
    for (int c = 0; c < 4; ++c)
      fb.insert(names[c], Imf::Slice(type, base + c * bytes, 4 * bytes, 4 * bytes * width));
    file.setFrameBuffer(fb);
    file.writePixels(height);
  } catch (const std::exception& e) {
    fail(ErrorKind::Io, "path '", path, "': writing EXR failed: ", e.what());
  }
}

void write_exr_float(const std::string& path, int width, int height, int channels,
                     const float* pixels, std::size_t row_stride_floats) {
  check_writable(path);
  try {
    Imf::Header header(width, height);
    static const char* rgba[4] = {"R", "G", "B", "A"};
    static const char* y[1] = {"Y"};
    const char** names = channels == 1 ? y : rgba;
    for (int c = 0; c < channels; ++c) header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
    Imf::OutputFile file(path.c_str(), header);
    Imf::FrameBuffer fb;
    char* base = reinterpret_cast<char*>(const_cast<float*>(pixels));
    for (int c = 0; c < channels; ++c)
      fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), channels * sizeof(float),
                                     row_stride_floats * sizeof(float)));
    file.setFrameBuffer(fb);
    file.writePixels(height);
  } catch (const std::exception& e) {
    fail(ErrorKind::Io, "path '", path, "': writing EXR failed: ", e.what());
  }
}

FloatImage read_exr(const std::string& path) {
  {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) fail(ErrorKind::Io, "path '", path, "': cannot open for reading");
    std::fclose(f);
  }
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    FloatImage img;
    img.width = dw.max.x - dw.min.x + 1;
    img.height = dw.max.y - dw.min.y + 1;
    if (img.width <= 0 || img.height <= 0 || img.width > 65536 || img.height > 65536)
      fail(ErrorKind::Parse, "path '", path, "': EXR size ", img.width, "x", img.height,
           " unsupported");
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
    img.channels = static_cast<int>(names.size());
    img.pixels.assign(static_cast<std::size_t>(img.width) * img.height * img.channels, 0.0f);
    Imf::FrameBuffer fb;
    const std::size_t xs = sizeof(float) * img.channels, ys = xs * img.width;
    char* base = reinterpret_cast<char*>(img.pixels.data()) -
                 static_cast<std::ptrdiff_t>(dw.min.x) * xs -
                 static_cast<std::ptrdiff_t>(dw.min.y) * ys;
    for (int c = 0; c < img.channels; ++c)
      fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xs, ys, 1, 1, 0.0));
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
