// What a render kernel runs on (core/render/render_image.hpp describes the operation): the
// validated, per-call constants (Plan), the depth scan's per-stripe result (StripeScan), the
// per-thread scratch of one block of pixels (Block), and the interface of a kernel set.
//
// Stages of one call (render_image.cpp): make_plan (render_plan.cpp: every check before a pixel is
// touched, then the constants) → the depth scan (depth_scan.hpp: validates depth and azimuth,
// counts, finds the bounding box) → the rows, by a fast kernel (fast_kernels.inc, compiled once
// per instruction set and picked at run time: kernel_dispatch.hpp) or by the scalar reference
// kernel (reference_kernel.hpp: the exact-Γ and airlight-ring paths, and the oracle every fast
// kernel is tested against, bit for bit).
#pragma once

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "core/common/image_view.hpp"
#include "core/render/render_atmosphere.hpp"
#include "core/render/render_image.hpp"

namespace aerial::render {

constexpr int kChunk = 256;       // pixels per inner block: Γ, masks and airlight stay in L1
constexpr int kMaxStripes = 256;  // parallel stripes per call (≤ thread_count)
constexpr std::uint32_t kInfBits = 0x7f800000u;
constexpr std::uint32_t kNegZeroBits = 0x80000000u;
constexpr std::uint32_t kKeepBits = 0xffffffffu;  // a NaN: no K the kernels compute
// Out-of-place float outputs at least this large are written with streaming stores (the fast
// apply path): far beyond L2, so the lines are not worth fetching only to be overwritten.
constexpr std::int64_t kStreamBytes = std::int64_t{8} << 20;

inline std::uint32_t float_bits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Per-call constants shared by all stripes.
struct Plan {
  RenderOp op;
  const RenderAtmosphere* from;
  const RenderAtmosphere* to;
  const ImageView* src;
  const ImageView* depth;
  const ImageView* dst;
  const ImageView* mask;
  const ImageView* azimuth;
  const float* ring;
  int ring_count;
  bool exact;
  bool in_place;
  float skip_m;   // process s > skip_m
  float floor_m;  // remove/transfer: Γ¹ < floor beyond this
  float gamma_floor;
  float inverse_floor;     // 1/gamma_floor
  float airlight[3];       // A (transfer: I∞¹), channel order R, G, B
  float target[3];         // B (transfer: I∞²)
  float ratio[3];          // transfer: I∞²/I∞¹
  int lane[3];             // memory lane of channel c (BGR8: R is lane 2)
  int channels;            // lanes per pixel (3 or 4)
  double skip_distance_m;  // the skip distance before rounding to float (reported)
  // Processing bounding box [x0, x1) × [y0, y1) from the scan.
  int x0, x1, y0, y1;
  // Apply on the table path: pixels at depths whose bits are ≥ this give values I·Γ + A·(1 − Γ)
  // at or above the sRGB encode's linear segment (kSrgbPolyLinearBelow), with I ≥ 0 and the
  // kernels' float operations; UINT32_MAX when no depth is known to (apply_above_linear_bits).
  std::uint32_t apply_above_linear_bits;
  // Rows y < row_fast_count, set by the scan when row_fast is not null: 1 where every pixel of the
  // row is processed and none is nearer than apply_above_linear_bits (render_image.cpp).
  std::uint8_t* row_fast = nullptr;
  int row_fast_count = 0;
};
constexpr int kMaxFastRows = 4320;  // the rows render_image.cpp keeps Plan::row_fast for (8K UHD)

// The smallest depth bits of a table knot from which apply stays above the sRGB linear segment
// (Plan::apply_above_linear_bits), for airlight A: with the table's knots non-increasing
// (GammaTable::non_increasing), Γ at any depth past knot j is ≤ knot j's, and
// r = I·Γ + (A − A·Γ) ≥ A − A·Γ(knot j) under monotone float rounding (I, Γ, A ≥ 0).
std::uint32_t apply_above_linear_bits(const GammaTable& table, const float airlight[3]);

// The rules of a render call's options that need no image, for operation op (InvalidArgument /
// Unsupported naming the field): the airlights finite, ≥ 0 and ≤ FLT_MAX (the kernels compute in
// float; transfer's source airlight > 0 and ≥ FLT_MIN, its gain target/source ≤
// kMaxTransferGain); remove_gamma_floor in [kMinGammaFloor, 1] (remove, transfer; for apply, which
// ignores it, a positive floor below kMinGammaFloor is refused too); the airlight ring (not for
// transfer; airlight_ring_rgb and airlight_ring_count given together, count in [1, 65536], values
// finite and ≥ 0, a view_azimuth image given with it); thread_count in [0, 1024]. make_plan runs
// these after the image views' own checks, then the rules that relate options to images (mask and
// view_azimuth format, size, overlap).
void check_render_options(RenderOp op, const RenderOptions& options);

// Smallest accepted positive remove_gamma_floor: below it 1/floor amplifies haze removal beyond
// float range (and below ~1e-38 the float floor flushes to 0).
constexpr double kMinGammaFloor = 1e-6;
// Largest transfer gain I∞²/I∞¹ per channel: I∞² + (I − I∞¹)·gain·min(Γ²/Γ¹, 1/floor) stays a
// finite float for images of ordinary range.
constexpr double kMaxTransferGain = 1e30;

// Worker threads of a render call: options.thread_count (checked in [0, 1024]), 0 →
// default_thread_count.
int render_thread_count(const RenderOptions& options, int default_thread_count);

// Validates every argument (InvalidArgument / Unsupported naming it: the views, then
// check_render_options, then the options against the views) and fills the plan up to the
// bounding box, which the scan sets.
Plan make_plan(RenderOp op, const RenderAtmosphere& from, const RenderAtmosphere* to,
               const ImageView& src, const ImageView& depth, const ImageView& dst,
               const RenderOptions& options, int thread_count);

// ---- the depth scan's result for one stripe of rows -------------------------------------------
struct StripeScan {
  std::int64_t need = 0, below = 0;
  int x0 = std::numeric_limits<int>::max(), x1 = -1, y0 = std::numeric_limits<int>::max(), y1 = -1;
  int bad_kind = 0;  // 0 none, 1 depth, 2 azimuth
  int bad_x = 0, bad_y = 0;
  float bad_value = 0;
};

// ---- per-thread scratch for one block of ≤ kChunk pixels ---------------------------------------
struct Block {
  alignas(64) float k[4 * kChunk];
  alignas(64) float a[4 * kChunk];  // A per lane
  alignas(64) float b[4 * kChunk];  // B per lane
  alignas(64) std::uint8_t on[4 * kChunk];
  alignas(64) float c0[4 * kChunk + 4];  // B − A·K per lane
  alignas(64) std::uint32_t need[kChunk], j1[kChunk], j2[kChunk];
  // Per 16-pixel step of an 8-bit block, a kernel's note of the lanes to encode again after its
  // vector loop, written only for the steps whose bit the kernel returns (or, kPassA, keeps).
  alignas(64) std::uint16_t redo[kChunk / 16];
  alignas(64) float f1[kChunk], f2[kChunk];
  alignas(64) float scratch[4 * kChunk];  // in place: the block's input pixels
  // Pixels this thread's blocks wrote as FLT_MAX because their result exceeds it (overflow_lane).
  std::int64_t overflowed = 0;
};

// Remove and transfer amplify (K up to 1/floor, times transfer's gain), so finite float pixels
// near float's range can make the kernels' I·K + (B − A·K) overflow (I·K, or A·K, beyond FLT_MAX:
// +inf, or inf − inf = NaN, which the clamp would turn into 0). The kernels flag a block where a
// processed lane's result is not finite and every kernel redoes those lanes here, in the same
// way: the update B + (I − A)·K in double, finite wherever the exact result is. A result above
// FLT_MAX is no float: it is written as FLT_MAX and its pixel counted
// (RenderReport::pixels_overflowed); a result ≤ 0 is 0, as the kernels clamp it.
inline float overflow_lane(float v, float k, float a, float b, bool* over) {
  const double r = static_cast<double>(b) + (static_cast<double>(v) - a) * k;
  if (!(r > 0.0)) return 0.0f;
  if (r > FLT_MAX) {
    *over = true;
    return FLT_MAX;
  }
  return static_cast<float>(r);
}

// The lanes of a float block (n pixels of kC lanes, colour lanes 0–2) whose update
// I·K + (B − A·K) is not finite from a finite input, redone by overflow_lane; returns the pixels
// written as FLT_MAX. k_of(j) is lane j's K (a NaN for a lane left alone), a_of(j) and b_of(j) its
// A and B.
template <typename K, typename A, typename B>
std::int64_t fix_overflow(const float* in, float* out, int n, int kC, K k_of, A a_of, B b_of) {
  std::int64_t pixels = 0;
  for (int i = 0; i < n; ++i) {
    bool over = false;
    for (int l = 0; l < 3; ++l) {
      const int j = kC * i + l;
      const float v = in[j], k = k_of(j);
      if (!std::isfinite(v) || std::isnan(k)) continue;
      const float a = a_of(j), b = b_of(j);
      if (std::isfinite(v * k + (b - a * k))) continue;
      out[j] = overflow_lane(v, k, a, b, &over);
    }
    pixels += over ? 1 : 0;
  }
  return pixels;
}

// Rows [y_begin, y_end) of the plan, the bounding box's columns processed, the rest copied.
using RowsFn = void (*)(const Plan&, int y_begin, int y_end, Block&);
using ScanFn = void (*)(const Plan&, int y_begin, int y_end, StripeScan&);

// One instruction set's kernels. rows() returns nullptr for a format it does not handle.
struct KernelSet {
  const char* isa;  // "reference", "baseline", "avx2", "avx512"
  ScanFn scan_rows;
  RowsFn (*rows)(RenderOp op, PixelFormat format, Transfer transfer);
  // The set's 8-bit encode of n linear floats (transfer Srgb or Linear), as its kernels run it;
  // for tests that hold it against srgb_encode_u8 on every float.
  void (*encode_u8)(const float* linear, std::uint8_t* code, std::int64_t n, Transfer transfer);
};

}  // namespace aerial::render
