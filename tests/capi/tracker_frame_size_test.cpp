// The tracker's probe pixels are drawn for one frame size: read from a smaller later frame (256,
// then 128 px) they would be out of bounds (read_linear_rgb from sky_changed). Probes are drawn
// again when the frame size or projection changes, and such a frame counts as a changed sky.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "aerial/aerial.h"

namespace {
constexpr double kDeg = M_PI / 180.0;

// Exactly size² RGB32F pixels on the heap, so ASan sees any read past them.
std::unique_ptr<float[]> render(int size, aerial_direction sun, aerial_image_view* view) {
  std::unique_ptr<float[]> px(new float[static_cast<std::size_t>(size) * size * 3]);
  view->data = px.get();
  view->width = view->height = size;
  view->stride_bytes = static_cast<int64_t>(size) * 12;
  view->format = AERIAL_PIXEL_FORMAT_RGB32F;
  view->transfer = AERIAL_TRANSFER_FUNCTION_LINEAR;
  aerial_sky_render_desc d;
  aerial_sky_render_desc_defaults(&d);
  d.turbidity = 3.0;
  d.sun = sun;
  EXPECT_EQ(aerial_sky_render(&d, view, nullptr), AERIAL_OK) << aerial_last_error();
  return px;
}
}  // namespace

TEST(TrackerFrameSize, SmallerLaterFrameIsNotReadOutOfBounds) {
  aerial_context* ctx = nullptr;
  ASSERT_EQ(aerial_context_create(nullptr, &ctx), AERIAL_OK);
  aerial_tracker_options o;
  aerial_tracker_options_defaults(&o);
  o.probe_count = 2000;  // many probes: some land beyond 128 px on the 256-px frame
  aerial_tracker* tr = nullptr;
  ASSERT_EQ(aerial_tracker_create(ctx, &o, &tr), AERIAL_OK) << aerial_last_error();
  const aerial_direction sun{40 * kDeg, 135 * kDeg};
  const int sizes[] = {256, 128, 256, 128};
  for (int k = 0; k < 4; ++k) {
    aerial_image_view v;
    auto px = render(sizes[k], sun, &v);
    aerial_projection proj;
    aerial_projection_defaults(&proj);
    proj.width = proj.height = sizes[k];
    aerial_tracker_result r;
    aerial_tracker_result_defaults(&r);
    ASSERT_EQ(aerial_tracker_update(tr, &v, &proj, sun, k * 0.1, nullptr, &r, nullptr), AERIAL_OK)
        << "frame " << k << ": " << aerial_last_error();
    EXPECT_TRUE(r.sky_changed) << "frame " << k << " has a new size: a changed sky";
    EXPECT_TRUE(r.estimated) << "frame " << k;
    EXPECT_NEAR(r.turbidity, 3.0, 0.05);
  }
  aerial_tracker_destroy(tr);
  aerial_context_destroy(ctx);
}
