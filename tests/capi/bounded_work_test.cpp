// Issue 10 row 7 / deliverable 3: bounded work. The sampler allowed 1000·N + 10^5 draws, so
// sample_count = 10^6 on a black sky ran 10^9 draws (past 120 s). sample_count is now at most
// 100000 (INVALID_ARGUMENT naming it beyond) and the draw budget is capped at 4·10^6, so any input
// returns a status within seconds.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "aerial/aerial.h"

namespace {

struct Black {
  std::vector<unsigned char> px = std::vector<unsigned char>(512 * 512 * 3, 0);
  aerial_image_view view{
      px.data(), 512, 512, 512 * 3, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_TRANSFER_FUNCTION_SRGB};
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// An estimate of a 512² black fisheye sky with `sample_count` samples; *seconds: how long it took.
aerial_status estimate_black_sky(int32_t sample_count, double* seconds) {
  Black black;
  aerial_projection proj;
  aerial_projection_defaults(&proj);
  proj.width = proj.height = 512;
  aerial_estimate_options o;
  aerial_estimate_options_defaults(&o);
  o.sample_count = sample_count;
  aerial_estimate_result r;
  aerial_estimate_result_defaults(&r);
  const auto t0 = std::chrono::steady_clock::now();
  const aerial_status s =
      aerial_turbidity_estimate(&black.view, &proj, aerial_direction{0.7, 2.3}, &o, &r);
  *seconds = seconds_since(t0);
  return s;
}

}  // namespace

TEST(BoundedWork, SampleCountAboveTheLimitIsInvalidArgument) {
  double seconds = 0;
  EXPECT_EQ(estimate_black_sky(1000000, &seconds), AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(aerial_last_error()).find("sample_count"), std::string::npos)
      << aerial_last_error();
  EXPECT_LT(seconds, 5.0);
}

TEST(BoundedWork, LargestSampleCountOnABlackSkyEndsWithinSeconds) {
  double seconds = 0;
  EXPECT_EQ(estimate_black_sky(100000, &seconds), AERIAL_ERROR_NO_DATA);
  EXPECT_NE(std::string(aerial_last_error()).find("draws"), std::string::npos)
      << aerial_last_error();
  EXPECT_LT(seconds, 10.0) << "the draw budget is not bounded";  // ASan build: ~1 s
}
