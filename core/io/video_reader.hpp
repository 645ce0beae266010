// Frames of a video file or an image sequence, for the tracker and the `aerial track` command.
// Video files go through the media component (libaerial_media.so: OpenCV videoio, FFmpeg). A
// source that names an existing file is that file; otherwise a source with '*', '?' or '[' is a
// glob(3) pattern, expanded (sorted) into an image sequence read with load_image.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/io/image_io.hpp"

namespace aerial {

class VideoReader {
 public:
  // Io / Parse / NotFound (empty pattern). max_pixels bounds each image-sequence frame the way it
  // bounds load_image.
  explicit VideoReader(const std::string& source, std::int64_t max_pixels = kDefaultMaxImagePixels);
  ~VideoReader();
  VideoReader(const VideoReader&) = delete;
  VideoReader& operator=(const VideoReader&) = delete;

  // Next frame (RGB8 sRGB for video; as loaded for image files). False at the end. A video that
  // ends before the frame count its container declares throws ErrorKind::Parse (truncated/corrupt).
  bool read(OwnedImage* frame);
  double fps() const { return fps_; }  // 0 when unknown (image sequences)
  long long frame_index() const { return index_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> files_;
  double fps_ = 0;
  long long index_ = 0;
  long long declared_frames_ = 0;  // the container's frame count (0: unknown); a video read
                                   // ends with ErrorKind::Parse when it stops short of it
  std::string source_;
  std::int64_t max_pixels_;
};

}  // namespace aerial
