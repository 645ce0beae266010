// aerial_render_apply / aerial_render_remove / aerial_render_transfer through the public header
// only: statuses and messages for bad input, reports, options versions, in place, memory bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "aerial/aerial.h"

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

struct Buffer {
  std::vector<unsigned char> bytes;
  aerial_image_view view{};
  Buffer(int w, int h, int format, int transfer, int pad = 0, int guard = 32) {
    view.width = w;
    view.height = h;
    view.format = format;
    view.transfer = transfer;
    view.stride_bytes = static_cast<int64_t>(w) * aerial_pixel_format_bytes(format) + pad;
    bytes.assign(view.stride_bytes * h + 2 * guard, 0x5A);
    view.data = bytes.data() + guard;
    for (int y = 0; y < h; ++y)
      std::memset(row(y), 0, static_cast<size_t>(w) * aerial_pixel_format_bytes(format));
  }
  unsigned char* row(int y) {
    return static_cast<unsigned char*>(view.data) + view.stride_bytes * y;
  }
  float* frow(int y) { return reinterpret_cast<float*>(row(y)); }
  bool guard_intact(int guard = 32) const {
    for (int i = 0; i < guard; ++i)
      if (bytes[i] != 0x5A || bytes[bytes.size() - 1 - i] != 0x5A) return false;
    return true;
  }
};

class RenderApi : public ::testing::Test {
 protected:
  void SetUp() override {
    aerial_context_options co;
    ASSERT_EQ(aerial_context_options_defaults(&co), AERIAL_OK);
    co.thread_count = 2;
    ASSERT_EQ(aerial_context_create(&co, &ctx), AERIAL_OK);
    ASSERT_EQ(aerial_atmosphere_defaults(&atm), AERIAL_OK);
    atm.turbidity = 4.36;
    ASSERT_EQ(aerial_render_options_defaults(&opt), AERIAL_OK);
    opt.airlight_rgb[0] = 0.8, opt.airlight_rgb[1] = 0.85, opt.airlight_rgb[2] = 0.9;
    ASSERT_EQ(aerial_render_report_defaults(&rep), AERIAL_OK);
  }
  void TearDown() override { aerial_context_destroy(ctx); }
  aerial_context* ctx = nullptr;
  aerial_atmosphere atm{};
  aerial_render_options opt{};
  aerial_render_report rep{};
};

void fill(Buffer& b, float v) {
  for (int y = 0; y < b.view.height; ++y)
    for (int x = 0; x < b.view.width * 3; ++x) b.frow(y)[x] = v + 0.001f * x;
}

TEST_F(RenderApi, ApplyRemoveRoundTripAndReport) {
  Buffer src(64, 8, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR, 4);
  Buffer depth(64, 8, AERIAL_PIXEL_FORMAT_R32F, AERIAL_TRANSFER_FUNCTION_LINEAR);
  Buffer hazy(64, 8, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR);
  Buffer back(64, 8, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR);
  fill(src, 0.1f);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 64; ++x)
      depth.frow(y)[x] = x < 16 ? 0.0f : 40.0f * x;  // ≤ 2.5 km: Γ > 0.05 at T = 4.36
  ASSERT_EQ(aerial_render_apply(ctx, &atm, &src.view, &depth.view, &hazy.view, &opt, &rep),
            AERIAL_OK)
      << aerial_last_error();
  EXPECT_EQ(rep.pixels_processed + rep.pixels_skipped, 64 * 8);
  EXPECT_EQ(rep.pixels_processed, 48 * 8);
  EXPECT_GT(rep.skip_distance_m, 0.1);    // T = 4.36: β_sc(450 nm) ≈ 5e-4 m⁻¹, 1/2048 at ~1 m
  EXPECT_LT(rep.skip_distance_m, 640.0);  // the nearest geometry (640 m) is hazed
  ASSERT_EQ(aerial_render_remove(ctx, &atm, &hazy.view, &depth.view, &back.view, &opt, &rep),
            AERIAL_OK)
      << aerial_last_error();
  EXPECT_EQ(rep.pixels_below_floor, 0);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 64 * 3; ++x) EXPECT_NEAR(back.frow(y)[x], src.frow(y)[x], 1e-5);
  // Exact Γ agrees with the table within 1/1024.
  Buffer exact(64, 8, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR);
  opt.exact = 1;
  ASSERT_EQ(aerial_render_apply(ctx, &atm, &src.view, &depth.view, &exact.view, &opt, nullptr),
            AERIAL_OK);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 64 * 3; ++x) EXPECT_NEAR(exact.frow(y)[x], hazy.frow(y)[x], 1.0 / 1024);
  EXPECT_TRUE(hazy.guard_intact());
}

// HDR pixels of 1e34 through T = 100 with floor 1e-6 (finite in, never +inf out): remove
// divides by Γ ≥ 1e-6, so 1e34 / 1e-6 = 1e40 is no float: written as FLT_MAX, counted, a warning
// in the message; 1e28 / 1e-6 = 1e34 is a float and is written as computed. Transfer likewise
// (with a gain of 1e6: 1e34 overflows, 1e20 does not).
TEST_F(RenderApi, HugeHdrPixelsStayFiniteAndOverflowIsCounted) {
  const int w = 16, h = 2;
  Buffer src(w, h, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR);
  Buffer depth(w, h, AERIAL_PIXEL_FORMAT_R32F, AERIAL_TRANSFER_FUNCTION_LINEAR);
  Buffer out(w, h, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) src.frow(y)[3 * x + c] = x < w / 2 ? 1e34f : 1e28f;
      depth.frow(y)[x] = 1e5f;  // 100 km at T = 100: Γ far below the floor
    }
  atm.turbidity = 100;
  opt.airlight_rgb[0] = opt.airlight_rgb[1] = opt.airlight_rgb[2] = 0.0;
  opt.remove_gamma_floor = 1e-6;
  for (int op = 0; op < 2; ++op) {
    aerial_atmosphere to = atm;
    to.turbidity = 2;
    ASSERT_EQ(aerial_render_report_defaults(&rep), AERIAL_OK);
    if (op == 1) {  // transfer: a positive source airlight, and a gain of 1e6 towards the target
      opt.airlight_rgb[0] = opt.airlight_rgb[1] = opt.airlight_rgb[2] = 1e-30;
      opt.target_airlight_rgb[0] = opt.target_airlight_rgb[1] = opt.target_airlight_rgb[2] = 1e-24;
      for (int y = 0; y < h; ++y)  // K ≤ 1e6 · 1/floor = 1e12: 1e20 stays a float
        for (int x = 3 * w / 2; x < 3 * w; ++x) src.frow(y)[x] = 1e20f;
    }
    const aerial_status s =
        op == 0
            ? aerial_render_remove(ctx, &atm, &src.view, &depth.view, &out.view, &opt, &rep)
            : aerial_render_transfer(ctx, &atm, &to, &src.view, &depth.view, &out.view, &opt, &rep);
    ASSERT_EQ(s, AERIAL_OK) << aerial_last_error();
    EXPECT_EQ(rep.pixels_overflowed, (w / 2) * h) << "op " << op;
    EXPECT_NE(std::string(aerial_last_error()).find("exceeds FLT_MAX"), std::string::npos)
        << aerial_last_error();
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < 3 * w; ++x) {
        const float v = out.frow(y)[x];
        ASSERT_TRUE(std::isfinite(v)) << "op " << op << " lane " << x << " = " << v;
        if (x < 3 * w / 2)
          EXPECT_EQ(v, std::numeric_limits<float>::max()) << "op " << op << " lane " << x;
        else if (op == 0)  // 1e28 / floor = 1e34 (float K and product: within 1e-6 relative)
          EXPECT_NEAR(v / 1e34, 1.0, 1e-6) << "lane " << x;
        else  // 1e20 · gain 1e6 · min(Γ²/Γ¹, 1/floor) (Γ²/Γ¹ > 1): amplified, and a float
          EXPECT_TRUE(v > 1e26f && v < std::numeric_limits<float>::max())
              << "lane " << x << " = " << v;
      }
  }
  // Ordinary values: no overflow, no message.
  fill(src, 0.1f);
  opt.airlight_rgb[0] = opt.airlight_rgb[1] = opt.airlight_rgb[2] = 0.5;
  ASSERT_EQ(aerial_render_remove(ctx, &atm, &src.view, &depth.view, &out.view, &opt, &rep),
            AERIAL_OK);
  EXPECT_EQ(rep.pixels_overflowed, 0);
  EXPECT_STREQ(aerial_last_error(), "");
}

TEST_F(RenderApi, TransferEqualIsIdentityInPlace) {
  Buffer img(31, 7, AERIAL_PIXEL_FORMAT_RGBA8, AERIAL_TRANSFER_FUNCTION_SRGB, 3);
  Buffer depth(31, 7, AERIAL_PIXEL_FORMAT_R32F, AERIAL_TRANSFER_FUNCTION_LINEAR);
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 31; ++x) {
      for (int c = 0; c < 4; ++c) img.row(y)[4 * x + c] = static_cast<unsigned char>(x * 8 + c + y);
      depth.frow(y)[x] = 500.0f * (x + 1);
    }
  std::vector<unsigned char> before = img.bytes;
  for (int i = 0; i < 3; ++i) opt.target_airlight_rgb[i] = opt.airlight_rgb[i];
  ASSERT_EQ(aerial_render_transfer(ctx, &atm, &atm, &img.view, &depth.view, &img.view, &opt, &rep),
            AERIAL_OK)
      << aerial_last_error();
  EXPECT_EQ(img.bytes, before);
}

TEST_F(RenderApi, BadInputStatusesNameTheArgument) {
  Buffer src(8, 4, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR);
  Buffer depth(8, 4, AERIAL_PIXEL_FORMAT_R32F, AERIAL_TRANSFER_FUNCTION_LINEAR);
  Buffer dst(8, 4, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) depth.frow(y)[x] = 1000.0f;
  auto expect = [&](aerial_status got, aerial_status want, const char* needle) {
    EXPECT_EQ(got, want) << aerial_status_name(got) << ": " << aerial_last_error();
    EXPECT_NE(std::string(aerial_last_error()).find(needle), std::string::npos)
        << "message: " << aerial_last_error() << " (wanted '" << needle << "')";
  };
  rep.pixels_processed = -7;
  // size mismatch
  Buffer depth_small(8, 3, AERIAL_PIXEL_FORMAT_R32F, AERIAL_TRANSFER_FUNCTION_LINEAR);
  expect(aerial_render_apply(ctx, &atm, &src.view, &depth_small.view, &dst.view, &opt, &rep),
         AERIAL_ERROR_INVALID_ARGUMENT, "depth size 8x3");
  // NaN and negative depth
  depth.frow(2)[5] = std::nanf("");
  expect(aerial_render_apply(ctx, &atm, &src.view, &depth.view, &dst.view, &opt, &rep),
         AERIAL_ERROR_INVALID_ARGUMENT, "depth(5, 2)");
  depth.frow(2)[5] = -3.0f;
  expect(aerial_render_apply(ctx, &atm, &src.view, &depth.view, &dst.view, &opt, &rep),
         AERIAL_ERROR_INVALID_ARGUMENT, "depth(5, 2) = -3");
  depth.frow(2)[5] = 1000.0f;
  // unsupported format
  Buffer r8(8, 4, AERIAL_PIXEL_FORMAT_R8, AERIAL_TRANSFER_FUNCTION_LINEAR);
  expect(aerial_render_apply(ctx, &atm, &r8.view, &depth.view, &r8.view, &opt, &rep),
         AERIAL_ERROR_UNSUPPORTED, "src.format");
  // NULL data, NULL views, NULL context
  aerial_image_view null_data = src.view;
  null_data.data = nullptr;
  expect(aerial_render_apply(ctx, &atm, &null_data, &depth.view, &dst.view, &opt, &rep),
         AERIAL_ERROR_INVALID_ARGUMENT, "src->data is NULL");
  expect(aerial_render_apply(ctx, &atm, &src.view, nullptr, &dst.view, &opt, &rep),
         AERIAL_ERROR_INVALID_ARGUMENT, "depth is NULL");
  expect(aerial_render_apply(nullptr, &atm, &src.view, &depth.view, &dst.view, &opt, &rep),
         AERIAL_ERROR_INVALID_ARGUMENT, "context is NULL");
  // stride too small
  aerial_image_view narrow = dst.view;
  narrow.stride_bytes = 8 * 12 - 4;
  expect(aerial_render_apply(ctx, &atm, &src.view, &depth.view, &narrow, &opt, &rep),
         AERIAL_ERROR_INVALID_ARGUMENT, "dst->stride_bytes");
  // src/dst formats differ
  Buffer dst8(8, 4, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_TRANSFER_FUNCTION_SRGB);
  expect(aerial_render_apply(ctx, &atm, &src.view, &depth.view, &dst8.view, &opt, &rep),
         AERIAL_ERROR_INVALID_ARGUMENT, "dst.format");
  // bad options
  aerial_render_options bad = opt;
  bad.struct_size = 8;
  expect(aerial_render_apply(ctx, &atm, &src.view, &depth.view, &dst.view, &bad, &rep),
         AERIAL_ERROR_INVALID_ARGUMENT, "options->struct_size");
  bad = opt;
  bad.airlight_rgb[2] = -1;
  expect(aerial_render_apply(ctx, &atm, &src.view, &depth.view, &dst.view, &bad, &rep),
         AERIAL_ERROR_INVALID_ARGUMENT, "airlight_rgb[2]");
  bad = opt;
  bad.airlight_ring_count = 4;  // ring pointer NULL
  expect(aerial_render_apply(ctx, &atm, &src.view, &depth.view, &dst.view, &bad, &rep),
         AERIAL_ERROR_INVALID_ARGUMENT, "airlight_ring_rgb is NULL");
  aerial_atmosphere bad_atm = atm;
  bad_atm.turbidity = 0.5;
  EXPECT_NE(aerial_render_apply(ctx, &bad_atm, &src.view, &depth.view, &dst.view, &opt, &rep),
            AERIAL_OK);
  // remove with Γ below the floor, asked to fail: OUT_OF_DOMAIN, nothing written
  for (int y = 0; y < 4; ++y) depth.frow(y)[0] = 5e5f;  // Γ(500 km) ≈ 0
  aerial_render_options strict = opt;
  strict.remove_fail_below_floor = 1;
  expect(aerial_render_remove(ctx, &atm, &src.view, &depth.view, &dst.view, &strict, &rep),
         AERIAL_ERROR_OUT_OF_DOMAIN, "remove_gamma_floor");
  EXPECT_EQ(rep.pixels_processed, -7);  // report untouched on failure
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 24; ++x) EXPECT_EQ(dst.frow(y)[x], 0.0f);
  EXPECT_TRUE(dst.guard_intact());
  // … and by default clamps and counts.
  ASSERT_EQ(aerial_render_remove(ctx, &atm, &src.view, &depth.view, &dst.view, &opt, &rep),
            AERIAL_OK);
  EXPECT_EQ(rep.pixels_below_floor, 4);
}

TEST_F(RenderApi, OlderOptionsAndNullOptions) {
  Buffer src(4, 2, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_TRANSFER_FUNCTION_SRGB);
  Buffer depth(4, 2, AERIAL_PIXEL_FORMAT_R32F, AERIAL_TRANSFER_FUNCTION_LINEAR);
  Buffer dst(4, 2, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_TRANSFER_FUNCTION_SRGB);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) depth.frow(y)[x] = kInf;
  EXPECT_EQ(aerial_render_apply(ctx, &atm, &src.view, &depth.view, &dst.view, nullptr, nullptr),
            AERIAL_OK);
  aerial_render_options old = opt;
  old.struct_size = offsetof(aerial_render_options, remove_fail_below_floor);
  EXPECT_EQ(aerial_render_apply(ctx, &atm, &src.view, &depth.view, &dst.view, &old, &rep),
            AERIAL_OK)
      << aerial_last_error();
  EXPECT_EQ(rep.pixels_processed, 0);
  EXPECT_EQ(rep.pixels_skipped, 8);
}

}  // namespace
