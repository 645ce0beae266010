#include "core/io/image_io.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "core/common/srgb.hpp"
#include "core/io/exr.hpp"
#include "core/io/file_write.hpp"
#include "core/io/image_limits.hpp"

namespace aerial {
namespace {

std::string extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string e = path.substr(dot + 1);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

bool is_8bit_ext(const std::string& e) { return e == "png" || e == "jpg" || e == "jpeg"; }

OwnedImage make_owned(int w, int h, PixelFormat f, Transfer t) {
  OwnedImage o;
  const std::size_t stride = static_cast<std::size_t>(w) * bytes_per_pixel(f);
  o.bytes.assign(stride * h, 0);
  o.view.data = o.bytes.data();
  o.view.width = w;
  o.view.height = h;
  o.view.stride_bytes = static_cast<std::int64_t>(stride);
  o.view.format = f;
  o.view.transfer = t;
  return o;
}

// The PNG's bytes with only the chunks that shape its pixels: IHDR, PLTE, tRNS, IDAT, IEND.
// Colour-management and text chunks (iCCP, sRGB, gAMA, cHRM, tEXt, ...) do not change what OpenCV
// decodes, but a malformed one makes libpng print "libpng warning: iCCP: ..." straight to stderr,
// between the CLI's own lines (issue 10 row 11). A file that is not a well-formed chunk sequence is
// refused (ErrorKind::Parse) when it ends inside a chunk; a bad signature is left to the decoder.
std::vector<unsigned char> png_pixel_chunks(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (b.size() < 8 || std::memcmp(b.data(), sig, 8) != 0) return b;
  std::vector<unsigned char> out(b.begin(), b.begin() + 8);
  std::size_t pos = 8;
  while (pos + 12 <= b.size()) {
    const std::size_t len = (std::size_t{b[pos]} << 24) | (std::size_t{b[pos + 1]} << 16) |
                            (std::size_t{b[pos + 2]} << 8) | std::size_t{b[pos + 3]};
    if (len > b.size() - pos - 12) break;  // a chunk cut short: the file is truncated
    const std::string type(reinterpret_cast<const char*>(&b[pos + 4]), 4);
    const bool keep = type == "IHDR" || type == "PLTE" || type == "tRNS" || type == "IDAT" ||
                      type == "IEND" || !(type[0] & 0x20);  // unknown critical: the decoder's call
    if (keep) out.insert(out.end(), b.begin() + pos, b.begin() + pos + 12 + len);
    pos += 12 + len;
    if (type == "IEND") return out;
  }
  // A file cut inside a chunk: refused here, before libpng prints "libpng error: ..." on stderr.
  if (pos != b.size())
    fail(ErrorKind::Parse, "path '", path, "': truncated PNG (the file ends inside a chunk at byte ",
         pos, ")");
  return out;
}

}  // namespace

OwnedImage load_image(const std::string& path) {
  const std::string e = extension(path);
  if (e == "exr") {
    FloatImage f = read_exr(path);
    const PixelFormat pf = f.channels == 4   ? PixelFormat::RGBA32F
                           : f.channels == 3 ? PixelFormat::RGB32F
                                             : PixelFormat::R32F;
    OwnedImage o = make_owned(f.width, f.height, pf, Transfer::Linear);
    std::memcpy(o.bytes.data(), f.pixels.data(), f.pixels.size() * sizeof(float));
    return o;
  }
  if (!is_8bit_ext(e))
    fail(ErrorKind::Unsupported, "path '", path, "': unknown image extension '.", e,
         "' (expected .png, .jpg, .jpeg or .exr)");
  {
    std::FILE* fp = std::fopen(path.c_str(), "rb");
    if (!fp) fail(ErrorKind::Io, "path '", path, "': cannot open for reading");
    std::fclose(fp);
  }
  check_png_jpeg_header_pixels(path);  // before OpenCV allocates what the header claims
  cv::Mat m = e == "png" ? cv::imdecode(png_pixel_chunks(path), cv::IMREAD_UNCHANGED)
                         : cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.empty()) fail(ErrorKind::Parse, "path '", path, "': not a readable PNG/JPEG image");
  if (m.depth() == CV_16U) m.convertTo(m, CV_8U, 1.0 / 257.0);
  if (m.depth() != CV_8U)
    fail(ErrorKind::Unsupported, "path '", path, "': pixel depth not 8/16-bit");
  cv::Mat rgb;
  PixelFormat pf = PixelFormat::RGB8;
  switch (m.channels()) {
    case 1:
      cv::cvtColor(m, rgb, cv::COLOR_GRAY2RGB);
      break;
    case 3:
      cv::cvtColor(m, rgb, cv::COLOR_BGR2RGB);
      break;
    case 4:
      cv::cvtColor(m, rgb, cv::COLOR_BGRA2RGBA);
      pf = PixelFormat::RGBA8;
      break;
    default:
      fail(ErrorKind::Unsupported, "path '", path, "': ", m.channels(), " channels");
  }
  OwnedImage o = make_owned(rgb.cols, rgb.rows, pf, Transfer::Srgb);
  for (int y = 0; y < rgb.rows; ++y)
    std::memcpy(o.bytes.data() + o.view.stride_bytes * y, rgb.ptr(y), o.view.stride_bytes);
  return o;
}

void save_image(const std::string& path, const ImageView& img) {
  const std::string e = extension(path);
  const int ch = channel_count(img.format);
  if (e == "exr") {
    std::vector<float> px(static_cast<std::size_t>(img.width) * img.height * ch);
    const auto& dec = srgb_decode_table();
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        for (int c = 0; c < ch; ++c) {
          float v;
          if (is_float(img.format)) {
            v = img.row<const float>(y)[x * ch + c];
          } else {
            const int src_c = img.format == PixelFormat::BGR8 ? 2 - c : c;
            const unsigned char b = img.row<const unsigned char>(y)[x * ch + src_c];
            const bool alpha = c == 3;
            v = (img.transfer == Transfer::Srgb && !alpha && img.format != PixelFormat::R8)
                    ? dec[b]
                    : b / 255.0f;
          }
          px[(static_cast<std::size_t>(y) * img.width + x) * ch + c] = v;
        }
    write_exr_float(path, img.width, img.height, ch, px.data(),
                    static_cast<std::size_t>(img.width) * ch);
    return;
  }
  if (!is_8bit_ext(e))
    fail(ErrorKind::Unsupported, "path '", path, "': unknown image extension '.", e,
         "' (expected .png, .jpg, .jpeg or .exr)");
  cv::Mat out(img.height, img.width, CV_8UC(ch));
  for (int y = 0; y < img.height; ++y) {
    unsigned char* dst = out.ptr(y);
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < ch; ++c) {
        unsigned char b;
        if (is_float(img.format)) {
          const float v = img.row<const float>(y)[x * ch + c];
          b = (c == 3 || img.transfer == Transfer::Srgb)
                  ? static_cast<unsigned char>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f)
                  : srgb_encode_u8(v);
        } else {
          b = img.row<const unsigned char>(y)[x * ch + c];
        }
        dst[x * ch + c] = b;
      }
  }
  if (ch == 3 && img.format != PixelFormat::BGR8) cv::cvtColor(out, out, cv::COLOR_RGB2BGR);
  if (ch == 4) cv::cvtColor(out, out, cv::COLOR_RGBA2BGRA);
  // Encoded in memory, then written by write_file_replace (temporary file, checked writes, fsync,
  // rename): cv::imwrite reports success for a file a full disk cut to 0 bytes.
  std::vector<unsigned char> encoded;
  bool ok = false;
  try {
    ok = cv::imencode("." + e, out, encoded);
  } catch (const cv::Exception& ex) {
    fail(ErrorKind::Io, "path '", path, "': cannot encode image: ", ex.what());
  }
  if (!ok || encoded.empty()) fail(ErrorKind::Io, "path '", path, "': cannot encode image");
  write_file_replace(path, encoded.data(), encoded.size());
}

}  // namespace aerial
