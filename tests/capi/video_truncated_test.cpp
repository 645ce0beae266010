// A video file that ends early (truncated download, a copy cut short) must not read as a shorter
// video ("no more frames", `aerial track` exit 0). The reader compares the frames it decoded with
// the count the container declares, and a video that ends early is AERIAL_ERROR_PARSE ("ends after
// N of its M frames"), exit 2 from `aerial track`. A complete video still reads to its end with
// AERIAL_OK and exit 0.
//
// The video is written here with OpenCV's VideoWriter (MJPG in AVI: in Debian's OpenCV without any
// extra codec) from rendered skies, then cut with `head -c`.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <string>

#include "aerial/aerial.h"

namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr int kFrames = 12;
const std::string kDir = AERIAL_BINARY_DIR;
// One pair of files per process: ctest runs each TEST of this file as its own process, in
// parallel, and each one's SetUpTestSuite writes the videos.
const std::string kFull = kDir + "/video_truncated_full_" + std::to_string(::getpid()) + ".avi";
const std::string kCut = kDir + "/video_truncated_cut_" + std::to_string(::getpid()) + ".avi";

long file_size(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 ? static_cast<long>(st.st_size) : -1;
}

int exit_status(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128;
}

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class VideoTruncated : public ::testing::Test {
 protected:
  static void TearDownTestSuite() {
    std::remove(kFull.c_str());
    std::remove(kCut.c_str());
    std::remove((kFull + ".out").c_str());
    std::remove((kFull + ".err").c_str());
  }
  static void SetUpTestSuite() {
    cv::VideoWriter w(kFull, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0, cv::Size(96, 96));
    ASSERT_TRUE(w.isOpened()) << "OpenCV cannot write MJPG/AVI";
    for (int k = 0; k < kFrames; ++k) {
      cv::Mat bgr(96, 96, CV_8UC3);
      aerial_image_view v{bgr.data,
                          96,
                          96,
                          static_cast<int64_t>(bgr.step[0]),
                          AERIAL_PIXEL_FORMAT_BGR8,
                          AERIAL_TRANSFER_FUNCTION_SRGB};
      aerial_sky_render_desc d;
      aerial_sky_render_desc_defaults(&d);
      d.turbidity = 3.0 + 0.2 * k;
      d.sun = aerial_direction{40 * kDeg, 135 * kDeg};
      ASSERT_EQ(aerial_sky_render(&d, &v, nullptr), AERIAL_OK) << aerial_last_error();
      w.write(bgr);
    }
    w.release();
    const long full = file_size(kFull);
    ASSERT_GT(full, 2000);
    // about half of the file: the header declares 12 frames, the data holds ~5 of them
    ASSERT_EQ(
        exit_status("head -c " + std::to_string(full / 2) + " '" + kFull + "' > '" + kCut + "'"),
        0);
  }

  // Frames read through the C ABI before the end (or the error); *status: the status that ended it.
  static int read_all(const std::string& path, aerial_status* status) {
    aerial_video* v = nullptr;
    *status = aerial_video_open(nullptr, path.c_str(), &v);
    if (*status != AERIAL_OK) return 0;
    int n = 0;
    for (;;) {
      aerial_image* img = nullptr;
      int32_t has = 0;
      *status = aerial_video_read(v, &img, &has);
      aerial_image_destroy(img);
      if (*status != AERIAL_OK || !has) break;
      ++n;
    }
    aerial_video_destroy(v);
    return n;
  }
};

TEST_F(VideoTruncated, CompleteVideoReadsToItsEnd) {
  aerial_status s;
  EXPECT_EQ(read_all(kFull, &s), kFrames);
  EXPECT_EQ(s, AERIAL_OK) << aerial_last_error();
}

TEST_F(VideoTruncated, TruncatedVideoIsAParseError) {
  aerial_status s;
  const int n = read_all(kCut, &s);
  EXPECT_LT(n, kFrames);
  ASSERT_EQ(s, AERIAL_ERROR_PARSE) << "a video cut short read as " << n << " frames, then OK";
  const std::string msg = aerial_last_error();
  EXPECT_NE(msg.find("of its 12 frames"), std::string::npos) << msg;
  EXPECT_NE(msg.find(kCut), std::string::npos) << msg;  // names the file
}

TEST_F(VideoTruncated, TrackExitStatus) {
  const std::string cli = kDir + "/bin/aerial";
  if (file_size(cli) < 0) GTEST_SKIP() << "no CLI at " << cli;
  const std::string args = " --sun-zenith-deg 40 --sun-azimuth-deg 135 --json";
  const std::string out = kFull + ".out", err = kFull + ".err";
  EXPECT_EQ(
      exit_status("'" + cli + "' track '" + kFull + "'" + args + " >'" + out + "' 2>'" + err + "'"),
      0)
      << slurp(err);
  EXPECT_EQ(
      exit_status("'" + cli + "' track '" + kCut + "'" + args + " >'" + out + "' 2>'" + err + "'"),
      2)
      << "a truncated video must not end with exit 0";
  const std::string e = slurp(err);
  EXPECT_EQ(e.rfind("aerial track: AERIAL_ERROR_PARSE", 0), 0u)
      << "stderr must hold only the CLI's own line (no FFmpeg decoder log):\n"
      << e;
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
  EXPECT_NE(e.find("of its 12 frames"), std::string::npos) << e;
}
}  // namespace
