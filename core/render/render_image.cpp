// A render call (render_image.hpp): plan (render_plan.cpp: validation and constants), the depth
// scan and the rows, both by the kernel set kernel_dispatch.hpp picks (the reference kernel for
// exact Γ and the airlight ring), in parallel stripes.
#include "core/render/render_image.hpp"

#include <algorithm>
#include <atomic>
#include <opencv2/core.hpp>
#include <thread>
#include <vector>

#include "core/common/error.hpp"
#include "core/render/kernel_dispatch.hpp"
#include "core/render/reference_kernel.hpp"
#include "core/render/render_plan.hpp"

namespace aerial {

using namespace render;

namespace {

// Rows [begin, end) of `count` split into `parts` nearly equal pieces.
void split(int begin, int end, int parts, int i, int* b, int* e) {
  const std::int64_t n = end - begin;
  *b = begin + static_cast<int>(n * i / parts);
  *e = begin + static_cast<int>(n * (i + 1) / parts);
}

class ScanBody : public cv::ParallelLoopBody {
 public:
  ScanBody(const Plan& p, ScanFn scan, StripeScan* out, int stripes)
      : p_(p), scan_(scan), out_(out), stripes_(stripes) {}
  void operator()(const cv::Range& r) const override {
    for (int i = r.start; i < r.end; ++i) {
      int b, e;
      split(0, p_.src->height, stripes_, i, &b, &e);
      scan_(p_, b, e, out_[i]);
    }
  }

 private:
  const Plan& p_;
  ScanFn scan_;
  StripeScan* out_;
  int stripes_;
};

class RenderBody : public cv::ParallelLoopBody {
 public:
  RenderBody(const Plan& p, RowsFn fn, int stripes, std::atomic<std::int64_t>* overflowed)
      : p_(p), fn_(fn), stripes_(stripes), overflowed_(overflowed) {}
  void operator()(const cv::Range& r) const override {
    Block blk;
    // Constant airlight: fill the A/B lane patterns once (the ring overwrites them per block).
    for (int i = 0; i < kChunk; ++i) {
      for (int c = 0; c < 3; ++c) {
        blk.a[p_.channels * i + p_.lane[c]] = p_.airlight[c];
        blk.b[p_.channels * i + p_.lane[c]] =
            p_.op == RenderOp::Transfer ? p_.target[c] : p_.airlight[c];
      }
      if (p_.channels == 4) blk.a[4 * i + 3] = blk.b[4 * i + 3] = 0.0f;
    }
    for (int i = r.start; i < r.end; ++i) {
      // Each stripe takes an equal share of the bounding-box rows (the work) and of the others.
      int b, e;
      split(p_.y0, p_.y1, stripes_, i, &b, &e);
      fn_(p_, b, e, blk);
      if (!p_.in_place) {
        const int outside = p_.y0 + (p_.src->height - p_.y1);
        int ob, oe;
        split(0, outside, stripes_, i, &ob, &oe);
        // outside rows are [0, y0) ∪ [y1, H); map the index range onto them.
        auto row_of = [&](int k) { return k < p_.y0 ? k : k - p_.y0 + p_.y1; };
        for (int k = ob; k < oe; ++k) fn_(p_, row_of(k), row_of(k) + 1, blk);
      }
    }
    if (blk.overflowed != 0) overflowed_->fetch_add(blk.overflowed, std::memory_order_relaxed);
  }

 private:
  const Plan& p_;
  RowsFn fn_;
  int stripes_;
  std::atomic<std::int64_t>* overflowed_;
};

void run_parallel(const cv::ParallelLoopBody& body, int stripes) {
  if (stripes <= 1) {
    body(cv::Range(0, 1));
  } else {
#if defined(__SANITIZE_THREAD__)
    // ThreadSanitizer builds (.ci/tsan.sh): Debian's OpenCV runs parallel_for_ on TBB, which is not
    // instrumented, so TSan cannot see its joins and reports every stripe as racing with the
    // caller. Here the same stripes run on std::threads that TSan sees start and join, so a real
    // race between stripes, or with the caller, is still reported.
    std::vector<std::thread> workers;
    workers.reserve(stripes);
    for (int k = 0; k < stripes; ++k)
      workers.emplace_back([&body, k] { body(cv::Range(k, k + 1)); });
    for (std::thread& w : workers) w.join();
#else
    cv::parallel_for_(cv::Range(0, stripes), body, stripes);
#endif
  }
}

}  // namespace

RenderReport render_aerial_perspective(RenderOp op, const RenderAtmosphere& from,
                                       const RenderAtmosphere* to, const ImageView& src,
                                       const ImageView& depth, const ImageView& dst,
                                       const RenderOptions& o, int thread_count) {
  Plan p = make_plan(op, from, to, src, depth, dst, o, thread_count);
  const bool in_place = p.in_place;
  const int height = src.height;
  const int stripes = std::max(1, std::min({thread_count, height, kMaxStripes}));

  // ---- scan ----
  // Rows the fast kernels may take without per-block checks (Plan::row_fast; beyond the first
  // kMaxFastRows they take them).
  std::uint8_t row_fast[kMaxFastRows];
  p.row_fast = row_fast;
  p.row_fast_count = std::min(height, kMaxFastRows);
  StripeScan scans[kMaxStripes];
  run_parallel(ScanBody(p, fast_kernels().scan_rows, scans, stripes), stripes);
  StripeScan total;
  for (int i = 0; i < stripes; ++i) {
    const StripeScan& s = scans[i];
    if (s.bad_kind != 0) {  // stripes are in row order: the first bad one has the smallest y
      if (s.bad_kind == 1)
        fail(ErrorKind::InvalidArgument, "depth(", s.bad_x, ", ", s.bad_y, ") = ", s.bad_value,
             ": expected metres ≥ 0 (0 or +inf = no geometry)");
      fail(ErrorKind::InvalidArgument, "view_azimuth(", s.bad_x, ", ", s.bad_y, ") = ", s.bad_value,
           ": must be finite (rad)");
    }
    total.need += s.need;
    total.below += s.below;
    total.x0 = std::min(total.x0, s.x0);
    total.x1 = std::max(total.x1, s.x1);
    total.y0 = std::min(total.y0, s.y0);
    total.y1 = std::max(total.y1, s.y1);
  }
  if (o.fail_below_floor && total.below > 0)
    fail(ErrorKind::OutOfDomain, "depth: ", total.below, " pixels lie beyond ", p.floor_m,
         " m, where Γ < remove_gamma_floor = ", o.remove_gamma_floor,
         " and the inverse of Eq. 16 is unstable (lower the floor, or let Γ be clamped)");

  RenderReport report;
  report.pixels_processed = total.need;
  report.pixels_skipped = static_cast<std::int64_t>(src.width) * height - total.need;
  report.skip_distance_m = p.skip_distance_m;
  report.pixels_below_floor = total.below;
  if (total.need == 0) {
    p.x0 = p.x1 = 0;
    p.y0 = p.y1 = 0;
  } else {
    p.x0 = total.x0, p.x1 = total.x1, p.y0 = total.y0, p.y1 = total.y1;
  }
  if (total.need == 0 && in_place) return report;

  // ---- render ----
  // The fast kernels take the table path (no exact Γ, no airlight ring); the reference the rest.
  const bool fast = !p.exact && p.ring == nullptr;
  const KernelSet& kernels = fast ? fast_kernels() : reference_kernels();
  const RowsFn fn = kernels.rows(op, src.format, src.transfer);
  std::atomic<std::int64_t> overflowed{0};
  run_parallel(RenderBody(p, fn, stripes, &overflowed), stripes);
  report.pixels_overflowed = overflowed.load();
  return report;
}

}  // namespace aerial
