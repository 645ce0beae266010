// Paired timing of two builds of one fast kernel set in one process (bench/kernel_ab.py builds it):
// kernels_ab_old (the kernel files of an older revision) and kernels_ab_new (the working tree's),
// both compiled from core/render/fast_kernels_<isa>.cpp with its namespace renamed. Every
// repetition runs the two back to back on the same frame, in alternating order, so that the drift
// of a shared machine (its speed moves by up to 2x within minutes) hits both alike; the ratio is
// taken per pair. The outputs are compared byte for byte: a change meant to keep the bits that
// does not fails here.
//
// Frames as render_bench's BM_AerialFormat (bench/bench_frames.hpp: pixels, depth, atmospheres),
// every pixel processed, one thread, out of place. The kernel is called directly on a plan (the
// depth scan runs once before, untimed), so only the kernel is timed.
//
// Usage: kernel_ab WIDTH HEIGHT REPETITIONS ISA  → one line per format and operation:
//   fmt op old_min_ns_per_px new_min_ns_per_px paired_median_ratio outputs(same|DIFFER)
// Exits 77 when this CPU cannot run ISA (not in available_render_isas()).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench/bench_frames.hpp"
#include "core/context/context.hpp"
#include "core/render/kernel_dispatch.hpp"
#include "core/render/render_cache.hpp"
#include "core/render/render_image.hpp"
#include "core/render/render_plan.hpp"

namespace aerial::render {
namespace kernels_ab_old {
const KernelSet& kernels();
}
namespace kernels_ab_new {
const KernelSet& kernels();
}
}  // namespace aerial::render

namespace {

using namespace aerial;
using namespace aerial::render;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: kernel_ab WIDTH HEIGHT REPETITIONS ISA\n");
    return 2;
  }
  const std::vector<std::string> isas = available_render_isas();
  if (std::find(isas.begin(), isas.end(), argv[4]) == isas.end()) {
    std::fprintf(stderr, "kernel_ab: this CPU has no %s\n", argv[4]);
    return 77;
  }
  const int w = std::atoi(argv[1]), h = std::atoi(argv[2]), reps = std::atoi(argv[3]);
  if (w < 16 || h < 1 || reps < 1) {
    std::fprintf(stderr, "kernel_ab: WIDTH ≥ 16, HEIGHT ≥ 1, REPETITIONS ≥ 1\n");
    return 2;
  }
  std::vector<float> depth(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      depth[static_cast<std::size_t>(y) * w + x] = aerial::bench::frame_depth_m(x, y);
  const ImageView dv{depth.data(), w, h, std::int64_t{w} * 4, PixelFormat::R32F, Transfer::Linear};
  const Context ctx(5.0, 1);
  Atmosphere atm, hazier;
  atm.turbidity = aerial::bench::kTurbidity;
  hazier.turbidity = aerial::bench::kHazierTurbidity;
  RenderOptions o;
  o.thread_count = 1;
  using aerial::bench::kAirlight;
  using aerial::bench::kTargetAirlight;
  o.airlight_rgb = {kAirlight[0], kAirlight[1], kAirlight[2]};
  o.target_airlight_rgb = {kTargetAirlight[0], kTargetAirlight[1], kTargetAirlight[2]};
  const auto from = ctx.render_cache().get(ctx.response(), atm);
  const auto to = ctx.render_cache().get(ctx.response(), hazier);
  static Block block;
  for (int fmt = 0; fmt < 4; ++fmt)
    for (int op = 0; op < 3; ++op) {
      const PixelFormat pf = fmt == 0   ? PixelFormat::RGB32F
                             : fmt == 1 ? PixelFormat::RGB8
                             : fmt == 2 ? PixelFormat::RGBA8
                                        : PixelFormat::BGR8;
      const int ch = channel_count(pf);
      const std::int64_t stride = std::int64_t{w} * bytes_per_pixel(pf);
      const std::size_t floats = static_cast<std::size_t>(stride * h / 4 + 1);
      // One output buffer for both kernels' timed runs: with two, their placement (pages,
      // alignment against the input) made identical kernels differ by up to 8 % on full frames.
      // Each kernel's bytes are compared after the timing, from one more run each.
      std::vector<float> src(floats), out(floats), out_old(floats);
      const Transfer tr = fmt == 0 ? Transfer::Linear : Transfer::Srgb;
      const ImageView sv{src.data(), w, h, stride, pf, tr};
      ImageView ov = sv, nv = sv;
      ov.data = out.data();
      nv.data = out.data();
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          for (int c = 0; c < ch; ++c) {
            const int v = aerial::bench::frame_code(x, y, c);
            if (fmt == 0)
              sv.row<float>(y)[3 * x + c] = v / 255.0f;
            else
              sv.row<std::uint8_t>(y)[ch * x + c] = static_cast<std::uint8_t>(v);
          }
      const RenderOp rop = op == 0   ? RenderOp::Apply
                           : op == 1 ? RenderOp::Remove
                                     : RenderOp::Transfer;
      const RenderAtmosphere* target = op == 2 ? to.get() : nullptr;
      Plan po = make_plan(rop, *from, target, sv, dv, ov, o, 1);
      Plan pn = make_plan(rop, *from, target, sv, dv, nv, o, 1);
      // The scan's row marks, which kernels may use (the scan runs once, untimed, as it is not
      // the kernel).
      std::vector<std::uint8_t> row_fast(static_cast<std::size_t>(h));
      for (Plan* p : {&po, &pn}) {
        p->x0 = 0, p->x1 = w, p->y0 = 0, p->y1 = h;
        p->row_fast = row_fast.data();
        p->row_fast_count = h;
      }
      StripeScan scan;
      kernels_ab_new::kernels().scan_rows(pn, 0, h, scan);
      const RowsFn f_old = kernels_ab_old::kernels().rows(rop, pf, sv.transfer);
      const RowsFn f_new = kernels_ab_new::kernels().rows(rop, pf, sv.transfer);
      std::vector<double> t_old, t_new, ratio;
      for (int r = 0; r < reps; ++r) {
        const bool old_first = r % 2 == 0;
        const Clock::time_point t0 = Clock::now();
        old_first ? f_old(po, 0, h, block) : f_new(pn, 0, h, block);
        const Clock::time_point t1 = Clock::now();
        old_first ? f_new(pn, 0, h, block) : f_old(po, 0, h, block);
        const Clock::time_point t2 = Clock::now();
        const double a = old_first ? seconds(t0, t1) : seconds(t1, t2);
        const double b = old_first ? seconds(t1, t2) : seconds(t0, t1);
        t_old.push_back(a);
        t_new.push_back(b);
        ratio.push_back(b / a);
      }
      f_old(po, 0, h, block);
      out_old = out;
      std::fill(out.begin(), out.end(), 0.0f);
      f_new(pn, 0, h, block);
      const bool same = std::memcmp(out_old.data(), out.data(), floats * sizeof(float)) == 0;
      std::sort(t_old.begin(), t_old.end());
      std::sort(t_new.begin(), t_new.end());
      std::sort(ratio.begin(), ratio.end());
      const double px = static_cast<double>(w) * h;
      std::printf("%d %d %.4f %.4f %.4f %s\n", fmt, op, t_old[0] * 1e9 / px, t_new[0] * 1e9 / px,
                  ratio[ratio.size() / 2], same ? "same" : "DIFFER");
    }
  return 0;
}
