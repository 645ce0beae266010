// Frame sources: a video file written with OpenCV (MJPG/AVI) and a glob image sequence.
#include "core/io/video_reader.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <string>

#include "core/common/error.hpp"

using namespace aerial;

TEST(VideoReader, ReadsAVideoFileInOrderAsRgb) {
  const std::string path = testing::TempDir() + "aerial_video_test.avi";
  {
    cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 12.0, cv::Size(64, 48));
    if (!w.isOpened()) GTEST_SKIP() << "OpenCV has no MJPG writer here";
    for (int k = 0; k < 5; ++k)
      w.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(10 + 40 * k, 0, 200)));  // BGR
  }
  VideoReader r(path);
  EXPECT_NEAR(r.fps(), 12.0, 1e-6);
  OwnedImage f;
  int n = 0;
  while (r.read(&f)) {
    ASSERT_EQ(f.view.width, 64);
    ASSERT_EQ(f.view.format, PixelFormat::RGB8);
    const unsigned char* px = f.view.row<const unsigned char>(24) + 3 * 32;
    EXPECT_NEAR(px[0], 200, 6) << "R (was written as BGR)";  // JPEG: a few codes of error
    EXPECT_NEAR(px[2], 10 + 40 * n, 6) << "B";
    ++n;
  }
  EXPECT_EQ(n, 5);
  std::remove(path.c_str());
}

TEST(VideoReader, ExpandsAndSortsAPattern) {
  const std::string dir = testing::TempDir();
  for (int k : {2, 0, 1})
    cv::imwrite(dir + "aerial_seq_" + std::to_string(k) + ".png",
                cv::Mat(4, 4, CV_8UC3, cv::Scalar(0, 0, 50 * k)));
  VideoReader r(dir + "aerial_seq_*.png");
  OwnedImage f;
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(r.read(&f));
    EXPECT_EQ(f.view.row<const unsigned char>(0)[0], 50 * k);  // sorted by name
  }
  EXPECT_FALSE(r.read(&f));
  for (int k = 0; k < 3; ++k)
    std::remove((dir + "aerial_seq_" + std::to_string(k) + ".png").c_str());
}

TEST(VideoReader, BadSources) {
  EXPECT_THROW(VideoReader("/nonexistent/video.mp4"), Error);
  EXPECT_THROW(VideoReader("/nonexistent/dir/*.png"), Error);
  const std::string junk = testing::TempDir() + "aerial_junk.mp4";
  std::FILE* f = std::fopen(junk.c_str(), "wb");
  std::fputs("not a video", f);
  std::fclose(f);
  EXPECT_THROW(VideoReader(junk.c_str()), Error);
  std::remove(junk.c_str());
}
