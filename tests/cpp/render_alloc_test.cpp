// Once an atmosphere's tables are cached, a render call allocates nothing. Counted by
// replacing the global operator new in this test binary; one thread, so no thread pool runs.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "core/context/aerial_perspective.hpp"
#include "core/render/render_image.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace aerial {
namespace {

ImageView view(std::vector<float>& v, int w, int h, PixelFormat f) {
  ImageView im;
  im.data = v.data();
  im.width = w;
  im.height = h;
  im.format = f;
  im.transfer = Transfer::Linear;
  im.stride_bytes = static_cast<std::int64_t>(w) * bytes_per_pixel(f);
  return im;
}

TEST(RenderAllocations, NoneOnceCached) {
  const Context ctx(5.0, 1);
  Atmosphere a, b;
  a.turbidity = 3.0;
  b.turbidity = 6.0;
  const int w = 300, h = 20;
  std::vector<float> src(w * h * 3, 0.25f), dst(w * h * 3), depth(w * h);
  for (int i = 0; i < w * h; ++i) depth[i] = 10.0f * (i % 5000);
  const ImageView s = view(src, w, h, PixelFormat::RGB32F),
                  t = view(dst, w, h, PixelFormat::RGB32F),
                  d = view(depth, w, h, PixelFormat::R32F);
  RenderOptions o;
  o.thread_count = 1;
  for (bool exact : {false, true}) {
    o.exact = exact;
    const long start = g_allocations.load();
    apply_aerial_perspective(ctx, a, s, d, t, o);            // builds and caches
    if (!exact) EXPECT_GT(g_allocations.load() - start, 0);  // the counter sees the table build
    remove_aerial_perspective(ctx, a, s, d, t, o);
    transfer_aerial_perspective(ctx, a, b, s, d, t, o);
    const long before = g_allocations.load();
    apply_aerial_perspective(ctx, a, s, d, t, o);
    remove_aerial_perspective(ctx, a, s, d, t, o);
    transfer_aerial_perspective(ctx, a, b, s, d, t, o);
    apply_aerial_perspective(ctx, a, s, d, s, o);  // in place
    EXPECT_EQ(g_allocations.load() - before, 0) << "exact = " << exact;
  }
}

}  // namespace
}  // namespace aerial
