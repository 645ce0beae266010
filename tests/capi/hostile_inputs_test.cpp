// Hostile inputs through the C ABI, each a class the CLI corpus (tests/fuzz/hostile_corpus.py)
// cannot reach from the command line or whose right answer is a value, not a refusal:
//  - video-file frames are held to the context's pixel limit, as image files are;
//  - a depth EXR is read from its channel by name: Z, never A; no channel by name is refused;
//  - a calibration file's declared image size is held to the pixel limit, its nesting is checked
//    before OpenCV's parser sees it;
//  - input files must be regular files (a camera CSV on /dev/zero or a FIFO is refused at once);
//  - messages quote a bounded excerpt of an input, never 100 kB of it.
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "aerial/aerial.h"
#include "tests/capi/owned_image.hpp"

namespace {

const std::string kDir =
    std::string(AERIAL_BINARY_DIR) + "/hostile_inputs_" + std::to_string(::getpid());

struct Context {
  aerial_context* ctx = nullptr;
  explicit Context(int64_t max_image_pixels = 0) {
    aerial_context_options o;
    aerial_context_options_defaults(&o);
    o.max_image_pixels = max_image_pixels;
    EXPECT_EQ(aerial_context_create(&o, &ctx), AERIAL_OK) << aerial_last_error();
  }
  ~Context() { aerial_context_destroy(ctx); }
};

void expect_error(aerial_status got, aerial_status want, const std::string& needle) {
  EXPECT_EQ(got, want) << aerial_status_name(got) << ": " << aerial_last_error();
  EXPECT_NE(std::string(aerial_last_error()).find(needle), std::string::npos)
      << "message '" << aerial_last_error() << "' does not name '" << needle << "'";
}

// An EXR of w×h FLOAT channels, each a constant.
void write_exr(const std::string& path, int w, int h, const std::map<std::string, float>& ch) {
  Imf::Header header(w, h);
  for (const auto& [name, value] : ch) header.channels().insert(name, Imf::Channel(Imf::FLOAT));
  std::vector<std::vector<float>> planes;
  Imf::FrameBuffer fb;
  for (const auto& [name, value] : ch) {
    planes.emplace_back(static_cast<std::size_t>(w) * h, value);
    fb.insert(name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(planes.back().data()),
                               sizeof(float), sizeof(float) * w));
  }
  Imf::OutputFile f(path.c_str(), header);
  f.setFrameBuffer(fb);
  f.writePixels(h);
}

class HostileInputs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ::mkdir(kDir.c_str(), 0700); }
  static void TearDownTestSuite() {
    std::system(("rm -rf '" + kDir + "'").c_str());  // the files each test wrote
  }
};

// Row 13: a 1200×1000 MJPG/AVI video under a limit of 10^6 pixels is refused at its first frame;
// under 2·10^6 it reads.
TEST_F(HostileInputs, VideoFramesHonourThePixelLimit) {
  const std::string avi = kDir + "/frames_1200x1000.avi";
  {
    cv::VideoWriter w(avi, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0, cv::Size(1200, 1000));
    ASSERT_TRUE(w.isOpened()) << "OpenCV cannot write MJPG/AVI";
    cv::Mat bgr(1000, 1200, CV_8UC3, cv::Scalar(200, 150, 100));
    for (int k = 0; k < 2; ++k) w.write(bgr);
  }
  for (const int64_t limit : {int64_t{1000000}, int64_t{2000000}}) {
    Context c(limit);
    aerial_video* v = nullptr;
    ASSERT_EQ(aerial_video_open(c.ctx, avi.c_str(), &v), AERIAL_OK) << aerial_last_error();
    aerial_image* img = nullptr;
    int32_t has = 0;
    const aerial_status s = aerial_video_read(v, &img, &has);
    if (limit < 1200 * 1000) {
      expect_error(s, AERIAL_ERROR_INVALID_ARGUMENT, "more than the limit of 1000000");
      EXPECT_EQ(img, nullptr);
      EXPECT_EQ(has, 0);
    } else {
      EXPECT_EQ(s, AERIAL_OK) << aerial_last_error();
      EXPECT_EQ(has, 1);
    }
    aerial_image_destroy(img);
    aerial_video_destroy(v);
  }
}

// Row 7: a depth EXR with channels A = 1 and Z = 10^4 is read from Z (every depth 10 km), and one
// whose channels name no image (A and "depth") is refused, naming them.
TEST_F(HostileInputs, DepthExrReadFromZNeverA) {
  const std::string az = kDir + "/depth_a_z.exr", ad = kDir + "/depth_a_depth.exr";
  write_exr(az, 8, 4, {{"A", 1.0f}, {"Z", 1e4f}});
  write_exr(ad, 8, 4, {{"A", 1.0f}, {"depth", 1e4f}});
  TestImage depth;
  ASSERT_EQ(depth.load(az.c_str()), AERIAL_OK) << aerial_last_error();
  ASSERT_EQ(depth.view.format, AERIAL_PIXEL_FORMAT_R32F);
  for (int y = 0; y < depth.view.height; ++y)
    for (int x = 0; x < depth.view.width; ++x) {
      const float* row = reinterpret_cast<const float*>(static_cast<const char*>(depth.view.data) +
                                                        depth.view.stride_bytes * y);
      ASSERT_EQ(row[x], 1e4f) << "pixel " << x << "," << y << " not read from Z";
    }
  expect_error(depth.load(ad.c_str()), AERIAL_ERROR_PARSE, "EXR channels A, depth");
}

// Row 3: the image size a calibration declares is held to the pixel limit, and a deeply nested
// file is refused before OpenCV parses it (100,000 '[' would overflow its parser's stack).
TEST_F(HostileInputs, CalibrationBoundedBeforeTheParser) {
  const std::string big = kDir + "/big_size.json", deep = kDir + "/deep.yaml";
  std::ofstream(big) << R"({"K": [[300, 0, 80], [0, 300, 80], [0, 0, 1]], "D": [0.1, 0.01, 0, 0],)"
                     << R"( "image_width": 2000000000, "image_height": 2000000000})";
  std::ofstream(deep) << "%YAML:1.0\nK: " << std::string(100000, '[') << "\n";
  aerial_projection p;
  aerial_projection_defaults(&p);
  p.width = 0;
  p.height = 0;
  expect_error(aerial_projection_load_calibration(&p, big.c_str()), AERIAL_ERROR_PARSE,
               "image_width");
  expect_error(aerial_projection_load_calibration(&p, deep.c_str()), AERIAL_ERROR_PARSE,
               "nested deeper than");
}

// Row 13: a camera CSV that is /dev/zero, a FIFO with no writer or a directory is refused at once
// (read to its end, /dev/zero never ends; a FIFO's open blocks until a writer comes).
TEST_F(HostileInputs, CameraCsvMustBeARegularFile) {
  Context c;
  const std::string fifo = kDir + "/camera.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto t0 = std::chrono::steady_clock::now();
  expect_error(aerial_context_load_camera_csv(c.ctx, "/dev/zero"), AERIAL_ERROR_IO,
               "not a regular file (a character device)");
  expect_error(aerial_context_load_camera_csv(c.ctx, fifo.c_str()), AERIAL_ERROR_IO,
               "not a regular file (a FIFO)");
  expect_error(aerial_context_load_camera_csv(c.ctx, kDir.c_str()), AERIAL_ERROR_IO,
               "not a regular file (a directory)");
  // Tolerance: generous for a loaded sanitizer build; a blocked open never returns at all.
  constexpr double kPromptSeconds = 5.0;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
            kPromptSeconds);
}

// Row 15: a message quotes at most a bounded excerpt of an input (a 100 kB camera name, path or
// CSV header).
TEST_F(HostileInputs, MessagesQuoteABoundedExcerpt) {
  // Bound: the fixed text of the longest of these messages plus the 256-byte path excerpt.
  constexpr std::size_t kMaxMessageBytes = 600;
  Context c;
  const std::string huge(100000, 'x');
  expect_error(aerial_context_set_camera(c.ctx, huge.c_str()), AERIAL_ERROR_NOT_FOUND,
               "(100000 bytes)");
  EXPECT_LT(std::string(aerial_last_error()).size(), kMaxMessageBytes);
  TestImage img;
  expect_error(img.load((huge + ".png").c_str()), AERIAL_ERROR_IO, "(100004 bytes)");
  EXPECT_LT(std::string(aerial_last_error()).size(), kMaxMessageBytes);
  int32_t value = 0;
  expect_error(aerial_projection_kind_from_name(huge.c_str(), &value), AERIAL_ERROR_NOT_FOUND,
               "(100000 bytes)");
  EXPECT_LT(std::string(aerial_last_error()).size(), kMaxMessageBytes);
  expect_error(aerial_scattering_model_from_name(huge.c_str(), &value), AERIAL_ERROR_NOT_FOUND,
               "(100000 bytes)");
  EXPECT_LT(std::string(aerial_last_error()).size(), kMaxMessageBytes);
  expect_error(aerial_robust_mode_from_name(huge.c_str(), &value), AERIAL_ERROR_NOT_FOUND,
               "(100000 bytes)");
  EXPECT_LT(std::string(aerial_last_error()).size(), kMaxMessageBytes);
  const std::string csv = kDir + "/header.csv";
  std::ofstream(csv) << "wavelength_nm," << huge << ",g,b\n380,1,1,1\n780,1,1,1\n";
  expect_error(aerial_context_load_camera_csv(c.ctx, csv.c_str()), AERIAL_ERROR_PARSE,
               "header column 2");
  EXPECT_LT(std::string(aerial_last_error()).size(), kMaxMessageBytes);
}

}  // namespace
