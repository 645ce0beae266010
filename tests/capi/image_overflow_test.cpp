// Integer and pointer overflow. A view with stride_bytes = 2^62 would overflow the kernels' byte
// range (view_range: stride × (height − 1)); an EXR whose data window starts at y = 10^9 would
// put a pointer a data window away from its buffer. Both are statuses.
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "aerial/aerial.h"
#include "tests/capi/owned_image.hpp"

namespace {

aerial_image_view view(void* data, int w, int h, int64_t stride, int32_t format) {
  aerial_image_view v;
  v.data = data;
  v.width = w;
  v.height = h;
  v.stride_bytes = stride;
  v.format = format;
  v.transfer = format == AERIAL_PIXEL_FORMAT_R32F ? AERIAL_TRANSFER_FUNCTION_LINEAR
                                                  : AERIAL_TRANSFER_FUNCTION_SRGB;
  return v;
}

}  // namespace

TEST(ImageOverflow, HugeStrideIsInvalidArgument) {
  aerial_context* ctx = nullptr;
  ASSERT_EQ(aerial_context_create(nullptr, &ctx), AERIAL_OK);
  aerial_atmosphere atm;
  aerial_atmosphere_defaults(&atm);
  std::vector<unsigned char> rgb(4 * 4 * 3, 128), out(4 * 4 * 3);
  std::vector<float> depth(4 * 4, 1000.0f);
  const int64_t huge = int64_t{1} << 62;
  for (int which = 0; which < 3; ++which) {
    aerial_image_view s = view(rgb.data(), 4, 4, 12, AERIAL_PIXEL_FORMAT_RGB8);
    aerial_image_view d = view(depth.data(), 4, 4, 16, AERIAL_PIXEL_FORMAT_R32F);
    aerial_image_view t = view(out.data(), 4, 4, 12, AERIAL_PIXEL_FORMAT_RGB8);
    const char* field = which == 0 ? "src" : which == 1 ? "depth" : "dst";
    (which == 0 ? s : which == 1 ? d : t).stride_bytes = huge;
    for (int op = 0; op < 3; ++op) {
      aerial_status st;
      if (op == 0)
        st = aerial_render_apply(ctx, &atm, &s, &d, &t, nullptr, nullptr);
      else if (op == 1)
        st = aerial_render_remove(ctx, &atm, &s, &d, &t, nullptr, nullptr);
      else
        st = aerial_render_transfer(ctx, &atm, &atm, &s, &d, &t, nullptr, nullptr);
      EXPECT_EQ(st, AERIAL_ERROR_INVALID_ARGUMENT) << field << " op " << op;
      const std::string msg = aerial_last_error();
      EXPECT_NE(msg.find(std::string(field) + "->stride_bytes"), std::string::npos) << msg;
    }
  }
  // stride × (height − 1) wrapping int64 exactly, and a span past the end of the address space
  aerial_image_view s = view(rgb.data(), 4, 3, (int64_t{1} << 62) + 4, AERIAL_PIXEL_FORMAT_RGB8);
  aerial_image_view d = view(depth.data(), 4, 3, 16, AERIAL_PIXEL_FORMAT_R32F);
  aerial_image_view t = view(out.data(), 4, 3, 12, AERIAL_PIXEL_FORMAT_RGB8);
  EXPECT_EQ(aerial_render_apply(ctx, &atm, &s, &d, &t, nullptr, nullptr),
            AERIAL_ERROR_INVALID_ARGUMENT);
  s.stride_bytes = INT64_MAX;
  EXPECT_EQ(aerial_render_apply(ctx, &atm, &s, &d, &t, nullptr, nullptr),
            AERIAL_ERROR_INVALID_ARGUMENT);
  // a plain, valid call still works
  s.stride_bytes = 12;
  EXPECT_EQ(aerial_render_apply(ctx, &atm, &s, &d, &t, nullptr, nullptr), AERIAL_OK)
      << aerial_last_error();
  aerial_context_destroy(ctx);
}

TEST(ImageOverflow, ExrDataWindowFarFromOriginIsLoaded) {
  // 16384×1 RGBA pixels at (x, y) = (−5, 10^9): a legal EXR, loaded as a 16384×1 image. The old
  // reader computed "buffer − min.y × row bytes", 2.6·10^14 bytes below the buffer (UBSan: pointer
  // overflow).
  const int W = 16384, H = 1;
  const std::string path =
      ::testing::TempDir() + "/aerial_far_window_" + std::to_string(getpid()) + ".exr";
  const Imath::Box2i dw(Imath::V2i(-5, 1000000000), Imath::V2i(-5 + W - 1, 1000000000 + H - 1));
  std::vector<float> px(static_cast<std::size_t>(W) * H * 4);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = 0.25f * static_cast<float>(i % 97);
  {
    Imf::Header h(Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(W - 1, H - 1)), dw);
    const char* names[4] = {"R", "G", "B", "A"};
    for (const char* n : names) h.channels().insert(n, Imf::Channel(Imf::FLOAT));
    Imf::OutputFile f(path.c_str(), h);
    Imf::FrameBuffer fb;
    for (int c = 0; c < 4; ++c)
      fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, px.data() + c, dw, 4 * sizeof(float),
                                           4 * sizeof(float) * W));
    f.setFrameBuffer(fb);
    f.writePixels(H);
  }
  TestImage img_owner;
  aerial_image_view& img = img_owner.view;
  ASSERT_EQ(img_owner.load(path.c_str()), AERIAL_OK) << aerial_last_error();
  EXPECT_EQ(img.width, W);
  EXPECT_EQ(img.height, H);
  EXPECT_EQ(img.format, AERIAL_PIXEL_FORMAT_RGBA32F);
  const float* p = static_cast<const float*>(img.data);
  for (std::size_t i = 0; i < px.size(); ++i) ASSERT_EQ(p[i], px[i]) << i;
  img_owner.reset();
  std::remove(path.c_str());
}
