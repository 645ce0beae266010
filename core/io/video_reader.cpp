#include "core/io/video_reader.hpp"

#include <glob.h>
#include <sys/stat.h>

#include <cstdlib>
#include <cstring>

#include "core/common/bounded_file.hpp"
#include "core/common/error.hpp"
#include "core/io/image_limits.hpp"
#include "core/io/media.hpp"

namespace aerial {

// A video file is decoded by the media component (libaerial_media.so, opencv_videoio).
struct VideoReader::Impl {
  const aerial_media_api* media = nullptr;
  void* video = nullptr;
  ~Impl() {
    if (video) media->video_close(video);
  }
};

VideoReader::VideoReader(const std::string& source, std::int64_t max_pixels)
    : impl_(std::make_unique<Impl>()), max_pixels_(max_pixels) {
  // A source that names an existing file is that file, even when its name holds a pattern
  // character ('clip[1].avi' is not a pattern that matches clip1.avi); otherwise a name with
  // '*', '?' or '[' is a pattern.
  struct stat st;
  const bool exists = ::stat(source.c_str(), &st) == 0;
  if (!exists && source.find_first_of("*?[") != std::string::npos) {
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
  std::fclose(open_input_file(source, "video", kMaxVideoFileBytes));  // a regular file, capped
  impl_->media = &require_media("video files need");
  aerial_media_error err{};
  double fps = 0;
  int64_t declared = 0;
  if (impl_->media->video_open(source.c_str(), &impl_->video, &fps, &declared, &err) != 0)
    media_fail(err, "");
  if (!impl_->video)
    fail(ErrorKind::Io, "video '", source,
         "': the media component opened it but returned no handle");
  fps_ = fps;
  declared_frames_ = declared;
  source_ = source;
}

VideoReader::~VideoReader() = default;

bool VideoReader::read(OwnedImage* frame) {
  if (!files_.empty()) {
    if (index_ >= static_cast<long long>(files_.size())) return false;
    *frame = load_image(files_[static_cast<std::size_t>(index_)], max_pixels_);
    ++index_;
    return true;
  }
  aerial_media_pixels px{};
  aerial_media_error err{};
  int32_t has_frame = 0;
  if (impl_->media->video_read(impl_->video, &px, &has_frame, &err) != 0)
    media_fail(err,
               "video '" + path_excerpt(source_) + "': frame " + std::to_string(index_) + ": ");
  if (!has_frame) {
    // The container declares its frame count (AVI/MP4/MOV headers: exact; otherwise FFmpeg's
    // duration × fps, hence a 1 % slack on long videos). Ending before it is a file cut short or
    // corrupt, not the end of the video, so it is an error, not a shorter video.
    if (declared_frames_ > 0 && index_ < declared_frames_ - declared_frames_ / 100)
      fail(ErrorKind::Parse, "video '", path_excerpt(source_), "': ends after ", index_, " of its ",
           declared_frames_, " frames (the file is truncated or corrupt)");
    return false;
  }
  // The module's frame comes from malloc (media_api.h) and is taken over once checked.
  OwnedImage o = adopt_media_pixels(
      *impl_->media, px, "video '" + source_ + "': frame " + std::to_string(index_) + ": ");
  // The pixel limit holds for video frames as for image files (image_limits.hpp): a larger frame
  // is refused (and freed) before any copy or estimate sees it.
  if (static_cast<std::int64_t>(px.width) * px.height > max_pixels_)
    fail(ErrorKind::InvalidArgument, "video '", path_excerpt(source_), "': frame ", index_, " is ",
         px.width, "x", px.height, " = ", static_cast<std::int64_t>(px.width) * px.height,
         " pixels, more than the limit of ", max_pixels_,
         " (aerial_context_options.max_image_pixels; without a context the default ",
         kDefaultMaxImagePixels, ")");
  *frame = std::move(o);
  ++index_;
  return true;
}

}  // namespace aerial
