#include "core/io/video_reader.hpp"

#include <glob.h>

#include <cstdlib>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/common/error.hpp"

namespace aerial {

struct VideoReader::Impl {
  cv::VideoCapture capture;
};

VideoReader::VideoReader(const std::string& source) : impl_(std::make_unique<Impl>()) {
  if (source.find_first_of("*?[") != std::string::npos) {
    glob_t g;
    std::memset(&g, 0, sizeof g);
    const int rc = ::glob(source.c_str(), 0, nullptr, &g);
    if (rc == 0)
      for (std::size_t i = 0; i < g.gl_pathc; ++i) files_.emplace_back(g.gl_pathv[i]);
    globfree(&g);
    if (files_.empty())
      fail(ErrorKind::NotFound, "frames '", source, "': the pattern matches no file");
    return;  // glob() returns the paths sorted
  }
  {
    std::FILE* f = std::fopen(source.c_str(), "rb");
    if (!f) fail(ErrorKind::Io, "video '", source, "': cannot open for reading");
    std::fclose(f);
  }
  // FFmpeg's own decoder log ("[mjpeg @ 0x...] overread 8" on a cut file) would add stray stderr
  // lines to the CLI's: quiet unless the user set a level (read once, when OpenCV first loads
  // FFmpeg). A damaged file is reported by read() as a status with a message instead.
  static const bool quiet_ffmpeg = [] { return ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0) == 0; }();
  (void)quiet_ffmpeg;
  // FFmpeg explicitly: letting OpenCV probe every backend also tries camera APIs (libdc1394 over
  // libusb), which leak and are not what a file needs.
  if (!impl_->capture.open(source, cv::CAP_FFMPEG) || !impl_->capture.isOpened())
    fail(ErrorKind::Parse, "video '", source,
         "': OpenCV cannot decode it (not a video, or codec missing)");
  fps_ = impl_->capture.get(cv::CAP_PROP_FPS);
  if (!(fps_ > 0 && fps_ < 1e4)) fps_ = 0;
  const double declared = impl_->capture.get(cv::CAP_PROP_FRAME_COUNT);
  if (declared > 0 && declared < 1e12) declared_frames_ = static_cast<long long>(declared);
  source_ = source;
}

VideoReader::~VideoReader() = default;

bool VideoReader::read(OwnedImage* frame) {
  if (!files_.empty()) {
    if (index_ >= static_cast<long long>(files_.size())) return false;
    *frame = load_image(files_[static_cast<std::size_t>(index_)]);
    ++index_;
    return true;
  }
  cv::Mat bgr;
  if (!impl_->capture.read(bgr) || bgr.empty()) {
    // The container declares its frame count (AVI/MP4/MOV headers: exact; otherwise FFmpeg's
    // duration × fps, hence a 1 % slack on long videos). Ending before it is a file cut short or
    // corrupt, not the end of the video (issue 10 row 11: a truncated video ended with exit 0).
    if (declared_frames_ > 0 && index_ < declared_frames_ - declared_frames_ / 100)
      fail(ErrorKind::Parse, "video '", source_, "': ends after ", index_, " of its ",
           declared_frames_, " frames (the file is truncated or corrupt)");
    return false;
  }
  if (bgr.type() != CV_8UC3)
    fail(ErrorKind::Unsupported, "video frame ", index_, ": not 8-bit BGR");
  OwnedImage o;
  const std::size_t row = static_cast<std::size_t>(bgr.cols) * 3;
  o.bytes.resize(row * bgr.rows);
  cv::Mat rgb(bgr.rows, bgr.cols, CV_8UC3, o.bytes.data(), row);
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  o.view.data = o.bytes.data();
  o.view.width = bgr.cols;
  o.view.height = bgr.rows;
  o.view.stride_bytes = static_cast<std::int64_t>(row);
  o.view.format = PixelFormat::RGB8;
  o.view.transfer = Transfer::Srgb;
  *frame = std::move(o);
  ++index_;
  return true;
}

}  // namespace aerial
