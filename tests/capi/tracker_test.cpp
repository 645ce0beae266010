// The tracker through the C ABI: defaults, a rendered sky sequence, statuses for bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "aerial/aerial.h"

namespace {
constexpr double kDeg = M_PI / 180.0;

std::vector<float> sky(double turbidity, aerial_direction sun, aerial_image_view* view) {
  std::vector<float> px(128 * 128 * 3);
  view->data = px.data();
  view->width = view->height = 128;
  view->stride_bytes = 128 * 12;
  view->format = AERIAL_PIXEL_FORMAT_RGB32F;
  view->transfer = AERIAL_TRANSFER_FUNCTION_LINEAR;
  aerial_sky_render_desc d;
  aerial_sky_render_desc_defaults(&d);
  d.turbidity = turbidity;
  d.sun = sun;
  EXPECT_EQ(aerial_sky_render(&d, view, nullptr), AERIAL_OK) << aerial_last_error();
  return px;
}
}  // namespace

TEST(TrackerApi, TracksASequence) {
  aerial_context* ctx = nullptr;
  ASSERT_EQ(aerial_context_create(nullptr, &ctx), AERIAL_OK);
  aerial_tracker* tr = nullptr;
  ASSERT_EQ(aerial_tracker_create(ctx, nullptr, &tr), AERIAL_OK) << aerial_last_error();
  aerial_context_destroy(ctx);  // the tracker keeps its own copy of the camera response
  const aerial_direction sun{40 * kDeg, 135 * kDeg};
  aerial_image_view a, b;
  const auto pa = sky(3.0, sun, &a), pb = sky(6.0, sun, &b);
  aerial_projection proj;
  aerial_projection_defaults(&proj);
  proj.width = proj.height = 128;
  aerial_tracker_result r;
  aerial_estimate_result e;
  int estimated = 0, rebuilt = 0;
  for (int k = 0; k < 10; ++k) {
    aerial_tracker_result_defaults(&r);
    aerial_estimate_result_defaults(&e);
    ASSERT_EQ(aerial_tracker_update(tr, k < 5 ? &a : &b, &proj, sun, k * 0.1, nullptr, &r, &e),
              AERIAL_OK)
        << aerial_last_error();
    estimated += r.estimated;
    rebuilt += r.lut_rebuilt;
    if (r.estimated) EXPECT_EQ(e.termination, AERIAL_TERMINATION_CONVERGED);
  }
  EXPECT_EQ(estimated, 2);
  EXPECT_EQ(rebuilt, 2);
  EXPECT_NEAR(r.turbidity, 6.0, 0.01);  // float frames: Table 1's float accuracy
  EXPECT_NEAR(r.lut_turbidity, r.turbidity, 0.01);
  // time going backwards, NULLs, bad options
  EXPECT_EQ(aerial_tracker_update(tr, &b, &proj, sun, 0.0, nullptr, &r, nullptr),
            AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(aerial_last_error()).find("time_s"), std::string::npos);
  EXPECT_EQ(aerial_tracker_update(nullptr, &b, &proj, sun, 5.0, nullptr, &r, nullptr),
            AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(aerial_tracker_update(tr, &b, &proj, aerial_direction{100 * kDeg, 0}, 5.0, nullptr, &r,
                                  nullptr),
            AERIAL_ERROR_OUT_OF_DOMAIN);
  aerial_tracker_destroy(tr);
  aerial_tracker_options o;
  aerial_tracker_options_defaults(&o);
  o.probe_count = 0;
  ASSERT_EQ(aerial_context_create(nullptr, &ctx), AERIAL_OK);
  EXPECT_EQ(aerial_tracker_create(ctx, &o, &tr), AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(aerial_last_error()).find("probe_count"), std::string::npos);
  EXPECT_EQ(tr, nullptr);
  aerial_context_destroy(ctx);
  EXPECT_EQ(aerial_tracker_destroy(nullptr), AERIAL_OK);
}

TEST(VideoApi, MissingSourceIsAStatus) {
  aerial_video* v = nullptr;
  EXPECT_EQ(aerial_video_open(nullptr, "/nonexistent/clip.mp4", &v), AERIAL_ERROR_IO);
  EXPECT_NE(std::string(aerial_last_error()).find("/nonexistent/clip.mp4"), std::string::npos);
  EXPECT_EQ(aerial_video_open(nullptr, "/nonexistent/*.png", &v), AERIAL_ERROR_NOT_FOUND);
  EXPECT_EQ(v, nullptr);
  EXPECT_EQ(aerial_video_destroy(nullptr), AERIAL_OK);
}

TEST(AirlightRingApi, SunSideSectorIsBrighter) {
  // The horizon of a Preetham sky is brightest below the sun: the ring shows it (a scalar
  // airlight cannot), with every value finite and ≥ 0.
  const aerial_direction sun{30 * kDeg, 0.0};
  aerial_image_view v;
  const auto px = sky(4.0, sun, &v);
  aerial_projection proj;
  aerial_projection_defaults(&proj);
  proj.width = proj.height = 128;
  float ring[8 * 3];
  ASSERT_EQ(aerial_airlight_ring_estimate(&v, &proj, 10 * kDeg, 95.0, 8, ring), AERIAL_OK)
      << aerial_last_error();
  for (float r : ring) EXPECT_TRUE(std::isfinite(r) && r >= 0);
  // The sector facing the sun (k = 0, azimuth 0) is brighter than the one opposite (k = 4).
  EXPECT_GT(ring[0] + ring[1] + ring[2], ring[12] + ring[13] + ring[14]);
  EXPECT_EQ(aerial_airlight_ring_estimate(&v, &proj, 10 * kDeg, 95.0, 0, ring),
            AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(aerial_last_error()).find("ring_count"), std::string::npos);
  EXPECT_EQ(aerial_airlight_ring_estimate(&v, &proj, 10 * kDeg, 95.0, 8, nullptr),
            AERIAL_ERROR_INVALID_ARGUMENT);
}
