// libcamera capture through the C ABI. CI machines have no camera: what is held there is that the
// calls answer with statuses (no crash, no hang, libcamera quiet) and that the no-camera path says
// so.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "aerial/aerial.h"

TEST(Capture, CountAndMissingCameraAreStatuses) {
  int64_t n = -1;
  const aerial_status s = aerial_capture_camera_count(&n);
  if (!aerial_capture_available()) {
    EXPECT_EQ(s, AERIAL_ERROR_UNSUPPORTED);
    EXPECT_NE(std::string(aerial_last_error()).find("libcamera"), std::string::npos);
    return;
  }
  ASSERT_EQ(s, AERIAL_OK) << aerial_last_error();
  ASSERT_GE(n, 0);
  aerial_image* img = nullptr;
  EXPECT_EQ(aerial_capture_frame(n, 1000, &img), AERIAL_ERROR_NOT_FOUND);  // one past the last
  EXPECT_NE(std::string(aerial_last_error()).find("camera index"), std::string::npos)
      << aerial_last_error();
  EXPECT_EQ(img, nullptr);
  char id[8];
  EXPECT_EQ(aerial_capture_camera_id(n, id, sizeof id), AERIAL_ERROR_NOT_FOUND);
  EXPECT_EQ(aerial_capture_frame(0, 1000, nullptr), AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(aerial_capture_camera_count(nullptr), AERIAL_ERROR_INVALID_ARGUMENT);
}
