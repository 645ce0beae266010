// The media component, libaerial_media.so: video files through opencv_videoio (FFmpeg), camera
// capture through libcamera (capture_libcamera.cpp). PNG and JPEG files are the core's own
// (core/io/png_decode.hpp, core/io/jpeg_codec.hpp). libaerial loads the module on first use
// (core/io/media.cpp); everything crosses as C types (core/io/media_api.h).
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "core/io/image_io.hpp"
#include "core/io/media_api.h"

namespace aerial::media {
bool capture_available();
std::vector<std::string> capture_camera_ids();
OwnedImage capture_frame(int index, int timeout_ms);
}  // namespace aerial::media

namespace {

using aerial::ErrorKind;
using aerial::fail;

void set_error(aerial_media_error* err, ErrorKind kind, const char* what) {
  if (!err) return;
  err->kind = static_cast<int32_t>(kind);
  std::strncpy(err->message, what, sizeof(err->message) - 1);
  err->message[sizeof(err->message) - 1] = '\0';
}

// Runs f, turning every exception into (err, non-zero): nothing is thrown across the boundary.
template <typename F>
int32_t guarded(aerial_media_error* err, F&& f) {
  try {
    f();
    return 0;
  } catch (const aerial::Error& e) {
    set_error(err, e.kind(), e.what());
  } catch (const cv::Exception& e) {
    set_error(err, e.code == cv::Error::StsNoMem ? ErrorKind::OutOfMemory : ErrorKind::Io,
              e.what());
  } catch (const std::bad_alloc&) {
    set_error(err, ErrorKind::OutOfMemory, "out of memory");
  } catch (const std::exception& e) {
    set_error(err, ErrorKind::Io, e.what());
  } catch (...) {
    set_error(err, ErrorKind::Io, "unknown error in the media component");
  }
  return 1;
}

void export_mat(const cv::Mat& m, int channels, bool bgr, aerial_media_pixels* out) {
  const std::size_t row = static_cast<std::size_t>(m.cols) * channels;
  auto* data = static_cast<unsigned char*>(std::malloc(row * m.rows + 1));
  if (!data) throw std::bad_alloc();
  for (int y = 0; y < m.rows; ++y) std::memcpy(data + row * y, m.ptr(y), row);
  out->data = data;
  out->width = m.cols;
  out->height = m.rows;
  out->channels = channels;
  out->bgr = bgr ? 1 : 0;
}

int32_t video_open(const char* path, void** video, double* fps, int64_t* declared_frames,
                   aerial_media_error* err) {
  return guarded(err, [&] {
    *video = nullptr;
    // FFmpeg's own decoder log ("[mjpeg @ 0x...] overread 8" on a cut file) would add stray
    // stderr lines to the CLI's: quiet unless the user set a level (read once, when OpenCV first
    // loads FFmpeg). A damaged file is reported by video_read as a status with a message instead.
    static const bool quiet_ffmpeg = [] {
      return ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0) == 0;
    }();
    (void)quiet_ffmpeg;
    auto cap = std::make_unique<cv::VideoCapture>();
    // FFmpeg explicitly: letting OpenCV probe every backend also tries camera APIs (libdc1394
    // over libusb), which leak and are not what a file needs.
    if (!cap->open(path, cv::CAP_FFMPEG) || !cap->isOpened())
      fail(ErrorKind::Parse, "video '", path,
           "': OpenCV cannot decode it (not a video, or codec missing)");
    double f = cap->get(cv::CAP_PROP_FPS);
    *fps = (f > 0 && f < 1e4) ? f : 0;
    const double declared = cap->get(cv::CAP_PROP_FRAME_COUNT);
    *declared_frames = (declared > 0 && declared < 1e12) ? static_cast<int64_t>(declared) : 0;
    *video = cap.release();
  });
}

int32_t video_read(void* video, aerial_media_pixels* out, int32_t* has_frame,
                   aerial_media_error* err) {
  return guarded(err, [&] {
    *has_frame = 0;
    cv::Mat bgr;
    if (!static_cast<cv::VideoCapture*>(video)->read(bgr) || bgr.empty()) return;
    if (bgr.type() != CV_8UC3) fail(ErrorKind::Unsupported, "video frame: not 8-bit BGR");
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    export_mat(rgb, 3, false, out);
    *has_frame = 1;
  });
}

void video_close(void* video) { delete static_cast<cv::VideoCapture*>(video); }

int32_t capture_available() { return aerial::media::capture_available() ? 1 : 0; }

int32_t capture_camera_count(int32_t* count, aerial_media_error* err) {
  return guarded(
      err, [&] { *count = static_cast<int32_t>(aerial::media::capture_camera_ids().size()); });
}

int32_t capture_camera_id(int32_t index, char* buffer, size_t capacity, aerial_media_error* err) {
  return guarded(err, [&] {
    const auto ids = aerial::media::capture_camera_ids();
    if (index < 0 || index >= static_cast<int32_t>(ids.size()))
      fail(ErrorKind::NotFound, "index = ", index, ": ", ids.size(), " camera(s) available");
    if (capacity == 0) fail(ErrorKind::BufferTooSmall, "buffer capacity 0");
    std::strncpy(buffer, ids[static_cast<std::size_t>(index)].c_str(), capacity - 1);
    buffer[capacity - 1] = '\0';
  });
}

int32_t capture_frame(int32_t index, int32_t timeout_ms, aerial_media_pixels* out,
                      aerial_media_error* err) {
  return guarded(err, [&] {
    aerial::OwnedImage img = aerial::media::capture_frame(index, timeout_ms);
    out->data = img.bytes.release();  // malloc'd (MallocBytes): handed over as it is
    out->width = img.view.width;
    out->height = img.view.height;
    out->channels = 3;
    out->bgr = img.view.format == aerial::PixelFormat::BGR8 ? 1 : 0;
  });
}

void release(void* buffer) { std::free(buffer); }

}  // namespace

extern "C" __attribute__((visibility("default"))) const aerial_media_api* aerial_media_module(
    uint32_t version) {
  static const aerial_media_api api = {
    sizeof(aerial_media_api),
    AERIAL_MEDIA_API_VERSION,
#if defined(AERIAL_HAVE_LIBCAMERA)
    "aerial media component: video (OpenCV videoio), libcamera",
#else
    "aerial media component: video (OpenCV videoio)",
#endif
    video_open,
    video_read,
    video_close,
    capture_available,
    capture_camera_count,
    capture_camera_id,
    capture_frame,
    release
  };
  return version == AERIAL_MEDIA_API_VERSION ? &api : nullptr;
}
