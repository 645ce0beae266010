#include "core/render/render_image.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/core.hpp>
#include <thread>
#include <type_traits>
#include <vector>

#include "core/common/error.hpp"
#include "core/common/srgb.hpp"
#include "core/render/srgb_codec.hpp"

namespace aerial {

namespace {

constexpr int kChunk = 256;       // pixels per inner block: Γ, masks and airlight stay in L1
constexpr int kMaxStripes = 256;  // parallel stripes per call (≤ thread_count)
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kTwoPi = 6.283185307179586;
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

const char* format_name(PixelFormat f) {
  switch (f) {
    case PixelFormat::RGB8:
      return "RGB8";
    case PixelFormat::RGBA8:
      return "RGBA8";
    case PixelFormat::BGR8:
      return "BGR8";
    case PixelFormat::RGB32F:
      return "RGB32F";
    case PixelFormat::RGBA32F:
      return "RGBA32F";
    case PixelFormat::R32F:
      return "R32F";
    case PixelFormat::R8:
      return "R8";
  }
  return "unknown";
}

// Field checks for views that reach core without the capi translation.
void check_view(const ImageView& v, const char* name) {
  if (v.data == nullptr) fail(ErrorKind::InvalidArgument, name, ".data is NULL");
  if (v.width <= 0 || v.height <= 0)
    fail(ErrorKind::InvalidArgument, name, " size ", v.width, "x", v.height, ": must be positive");
  const std::int64_t row = static_cast<std::int64_t>(v.width) * bytes_per_pixel(v.format);
  if (v.stride_bytes < row)
    fail(ErrorKind::InvalidArgument, name, ".stride_bytes = ", v.stride_bytes,
         ": below width × bytes per pixel = ", row);
  if (is_float(v.format) &&
      (reinterpret_cast<std::uintptr_t>(v.data) % alignof(float) != 0 || v.stride_bytes % 4 != 0))
    fail(ErrorKind::InvalidArgument, name, ".stride_bytes = ", v.stride_bytes, ", ", name,
         ".data = ", v.data, ": float images need data and stride_bytes multiples of 4");
}

void check_same_size(const ImageView& v, const ImageView& src, const char* name) {
  if (v.width != src.width || v.height != src.height)
    fail(ErrorKind::InvalidArgument, name, " size ", v.width, "x", v.height,
         ": must match src size ", src.width, "x", src.height);
}

// Byte range [first, last) a view touches.
void view_range(const ImageView& v, const unsigned char** first, const unsigned char** last) {
  *first = static_cast<const unsigned char*>(v.data);
  *last = *first + v.stride_bytes * (v.height - 1) +
          static_cast<std::int64_t>(v.width) * bytes_per_pixel(v.format);
}

bool overlaps(const ImageView& a, const ImageView& b) {
  const unsigned char *a0, *a1, *b0, *b1;
  view_range(a, &a0, &a1);
  view_range(b, &b0, &b1);
  return a0 < b1 && b0 < a1;
}

void check_airlight(const std::array<double, 3>& a, const char* name, bool positive) {
  for (int c = 0; c < 3; ++c) {
    if (!std::isfinite(a[c]) || a[c] < 0 || (positive && a[c] == 0))
      fail(ErrorKind::InvalidArgument, name, "[", c, "] = ", a[c],
           positive ? ": must be finite and > 0 (Eq. 18 divides by it)"
                    : ": must be finite and ≥ 0");
  }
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
  float inverse_floor;  // 1/gamma_floor
  float airlight[3];    // A (transfer: I∞¹), channel order R, G, B
  float target[3];      // B (transfer: I∞²)
  float ratio[3];       // transfer: I∞²/I∞¹
  int lane[3];          // memory lane of channel c (BGR8: R is lane 2)
  int channels;         // lanes per pixel (3 or 4)
  // Processing bounding box [x0, x1) × [y0, y1) from the scan.
  int x0, x1, y0, y1;
};

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
// AVX2 and baseline versions, picked at load time (no -march needed; any x86-64 runs it). Not
// under ASan/TSan: the ifunc resolver runs before the sanitizer runtime is up and crashes.
#define AERIAL_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define AERIAL_SIMD_CLONES
#endif

// ---- scan: validate depth (and azimuth), count, bounding box ---------------------------------
struct StripeScan {
  std::int64_t need = 0, below = 0;
  int x0 = std::numeric_limits<int>::max(), x1 = -1, y0 = std::numeric_limits<int>::max(), y1 = -1;
  int bad_kind = 0;  // 0 none, 1 depth, 2 azimuth
  int bad_x = 0, bad_y = 0;
  float bad_value = 0;
};

template <bool kMask, bool kAzimuth>
AERIAL_SIMD_CLONES void scan_row(const Plan& p, int y, StripeScan& out) {
  const int w = p.src->width;
  const float* d = p.depth->row<const float>(y);
  const std::uint8_t* m = kMask ? p.mask->row<const std::uint8_t>(y) : nullptr;
  const float* az = kAzimuth ? p.azimuth->row<const float>(y) : nullptr;
  // On the bits of non-negative floats the order is the integer order, so the tests are integer
  // compares (no float compares: they keep GCC from vectorising under -ftrapping-math).
  // Bad: NaN (> +inf bits) or sign bit set, except −0 (no geometry, like +0).
  const std::uint32_t* db = reinterpret_cast<const std::uint32_t*>(d);
  const std::uint32_t skip = float_bits(p.skip_m), floor_b = float_bits(p.floor_m);
  std::uint32_t bad = 0, bad_az = 0, need_count = 0, below = 0;  // w ≤ 65536: no overflow
  for (int x = 0; x < w; ++x) {
    const std::uint32_t v = db[x];
    bad |= (v > kInfBits) & (v != kNegZeroBits);
    std::uint32_t need = (v > skip) & (v < kInfBits);
    if (kMask) need &= (m[x] != 0);
    if (kAzimuth)
      bad_az |= need & ((reinterpret_cast<const std::uint32_t*>(az)[x] & 0x7fffffffu) >= kInfBits);
    need_count += need;
    below += need & (v > floor_b);
  }
  auto needed = [&](int x) {
    const std::uint32_t v = db[x];
    return v > skip && v < kInfBits && (!kMask || m[x] != 0);
  };
  int lo = 0, hi = w - 1;
  if (need_count > 0 && !(bad | bad_az)) {
    while (!needed(lo)) ++lo;
    while (!needed(hi)) --hi;
  }
  if (bad | bad_az) {
    for (int x = 0; x < w; ++x) {
      const float v = d[x];
      if (!(v >= 0.0f)) {
        out.bad_kind = 1, out.bad_x = x, out.bad_y = y, out.bad_value = v;
        return;
      }
      int need = (v > p.skip_m) & (v < kInf);
      if (kMask) need &= (m[x] != 0);
      if (kAzimuth && need && !(std::fabs(az[x]) <= FLT_MAX)) {
        out.bad_kind = 2, out.bad_x = x, out.bad_y = y, out.bad_value = az[x];
        return;
      }
    }
  }
  out.need += need_count;
  out.below += below;
  if (need_count > 0) {
    out.x0 = std::min(out.x0, lo);
    out.x1 = std::max(out.x1, hi + 1);
    out.y0 = std::min(out.y0, y);
    out.y1 = std::max(out.y1, y + 1);
  }
}

void scan_rows(const Plan& p, int y_begin, int y_end, StripeScan& out) {
  auto fn = p.mask ? (p.azimuth ? scan_row<true, true> : scan_row<true, false>)
                   : (p.azimuth ? scan_row<false, true> : scan_row<false, false>);
  for (int y = y_begin; y < y_end && out.bad_kind == 0; ++y) fn(p, y, out);
}

// ---- Γ block: K, the per-lane "process" flag and (ring) the per-pixel airlight ----------------
struct Block {
  alignas(64) float k[4 * kChunk];
  alignas(64) float a[4 * kChunk];  // A per lane
  alignas(64) float b[4 * kChunk];  // B per lane
  alignas(64) std::uint8_t on[4 * kChunk];
  alignas(64) float c0[4 * kChunk + 4];  // float fast path: B − A·K per lane
  alignas(64) std::uint32_t need[kChunk], j1[kChunk], j2[kChunk];
  alignas(64) float f1[kChunk], f2[kChunk];
  alignas(64) float scratch[4 * kChunk];  // in place: the block's input pixels
};

template <RenderOp kOp>
inline void k_of_gamma(const Plan& p, const float* g1, const float* g2, float* k3) {
  for (int c = 0; c < 3; ++c) {
    if (kOp == RenderOp::Apply) {
      k3[c] = g1[c];
    } else if (kOp == RenderOp::Remove) {
      k3[c] = 1.0f / std::max(g1[c], p.gamma_floor);
    } else {
      // Γ²/Γ¹ is stable while haze grows (≤ 1); only a clearer target can blow it up: bound it.
      k3[c] = p.ratio[c] * std::min(g2[c] / std::max(g1[c], FLT_MIN), p.inverse_floor);
    }
  }
}

template <RenderOp kOp, int kC>
void gamma_block(const Plan& p, int y, int x, int n, Block& blk) {
  const float* d = p.depth->row<const float>(y) + x;
  const std::uint8_t* m = p.mask ? p.mask->row<const std::uint8_t>(y) + x : nullptr;
  const GammaTable& t1 = p.from->table;
  const GammaTable* t2 = kOp == RenderOp::Transfer ? &p.to->table : nullptr;
  const int l0 = p.lane[0], l1 = p.lane[1], l2 = p.lane[2];
  const float skip = p.skip_m;
  for (int i = 0; i < n; ++i) {
    const float s = d[i];
    std::uint8_t need = (s > skip) & (s < kInf);
    if (m) need &= (m[i] != 0);
    float g1[3], g2[3] = {1.0f, 1.0f, 1.0f}, k3[3];
    if (!p.exact) {
      t1.lookup(s, g1);
      if (kOp == RenderOp::Transfer) t2->lookup(s, g2);
    } else if (need) {
      const auto e1 = p.from->gamma_exact(s);
      for (int c = 0; c < 3; ++c) g1[c] = static_cast<float>(e1[c]);
      if (kOp == RenderOp::Transfer) {
        const auto e2 = p.to->gamma_exact(s);
        for (int c = 0; c < 3; ++c) g2[c] = static_cast<float>(e2[c]);
      }
    } else {
      g1[0] = g1[1] = g1[2] = 1.0f;
    }
    k_of_gamma<kOp>(p, g1, g2, k3);
    float* k = blk.k + kC * i;
    std::uint8_t* on = blk.on + kC * i;
    k[l0] = k3[0], k[l1] = k3[1], k[l2] = k3[2];
    on[0] = on[1] = on[2] = need;
    if (kC == 4) k[3] = 1.0f, on[3] = 0;  // alpha: never processed
  }
  if (p.ring) {  // per-pixel airlight from the view azimuth (apply/remove: B = A)
    const float* az = p.azimuth->row<const float>(y) + x;
    const int nr = p.ring_count;
    for (int i = 0; i < n; ++i) {
      double t = static_cast<double>(az[i]) * (nr / kTwoPi);
      t -= nr * std::floor(t / nr);  // [0, nr) for any finite azimuth
      if (!(t >= 0.0 && t < nr)) t = 0.0;
      const int k0 = static_cast<int>(t);
      const int k1 = k0 + 1 == nr ? 0 : k0 + 1;
      const float f = static_cast<float>(t - k0);
      float* a = blk.a + kC * i;
      float* b = blk.b + kC * i;
      for (int c = 0; c < 3; ++c) {
        const float v = p.ring[3 * k0 + c] + f * (p.ring[3 * k1 + c] - p.ring[3 * k0 + c]);
        a[p.lane[c]] = v;
        b[p.lane[c]] = v;
      }
      if (kC == 4) a[3] = b[3] = 0.0f;
    }
  }
}

// ---- the flat per-lane update I' = on ? B + (I − A)·K : I ------------------------------------
template <RenderOp kOp>
void update_float(const float* in, float* out, const Block& blk, int lanes) {
  const float* k = blk.k;
  const float* a = blk.a;
  const float* b = blk.b;
  const std::uint8_t* on = blk.on;
  for (int j = 0; j < lanes; ++j) {
    const float v = in[j];
    float r = b[j] + (v - a[j]) * k[j];
    if (kOp != RenderOp::Apply) r = std::max(r, 0.0f);
    out[j] = on[j] ? r : v;
  }
}

template <bool kSrgb>
void update_u8(const std::uint8_t* in, std::uint8_t* out, const Block& blk, int lanes,
               const float* decode, const SrgbEncodeTable& enc) {
  const float* k = blk.k;
  const float* a = blk.a;
  const float* b = blk.b;
  const std::uint8_t* on = blk.on;
  for (int j = 0; j < lanes; ++j) {
    const std::uint8_t v = in[j];
    const float r = b[j] + (decode[v] - a[j]) * k[j];
    const std::uint8_t code = kSrgb ? srgb_encode_fast(enc, r) : linear_encode_u8(r);
    out[j] = on[j] ? code : v;
  }
}

const std::array<float, 256>& linear_u8_table() {
  static const std::array<float, 256> t = [] {
    std::array<float, 256> v{};
    for (int i = 0; i < 256; ++i) v[i] = static_cast<float>(i / 255.0);
    return v;
  }();
  return t;
}

template <RenderOp kOp, int kC, bool kFloat, bool kSrgb>
void render_rows(const Plan& p, int y_begin, int y_end, Block& blk) {
  const int lanes_per_px = kC;
  const std::int64_t px_bytes = kFloat ? 4 * kC : kC;
  const float* decode = kSrgb ? srgb_decode_table().data() : linear_u8_table().data();
  const SrgbEncodeTable& enc = srgb_encode_table();
  const int w = p.src->width;
  for (int y = y_begin; y < y_end; ++y) {
    const unsigned char* srow = p.src->row<const unsigned char>(y);
    unsigned char* drow = p.dst->row<unsigned char>(y);
    if (y < p.y0 || y >= p.y1) {
      if (!p.in_place) std::memcpy(drow, srow, w * px_bytes);
      continue;
    }
    if (!p.in_place) {
      std::memcpy(drow, srow, p.x0 * px_bytes);
      std::memcpy(drow + p.x1 * px_bytes, srow + p.x1 * px_bytes, (w - p.x1) * px_bytes);
    }
    for (int x = p.x0; x < p.x1; x += kChunk) {
      const int n = std::min(kChunk, p.x1 - x);
      gamma_block<kOp, kC>(p, y, x, n, blk);
      const int lanes = n * lanes_per_px;
      if (kFloat) {
        update_float<kOp>(reinterpret_cast<const float*>(srow) + x * kC,
                          reinterpret_cast<float*>(drow) + x * kC, blk, lanes);
      } else {
        update_u8<kSrgb>(srow + x * kC, drow + x * kC, blk, lanes, decode, enc);
      }
    }
  }
}

// ---- fused fast path (table Γ, one airlight): one pass per pixel, written to vectorise ---------
// Integer tests on the depth bits and integer blends keep every lane branch-free, so GCC
// vectorises the loop (table reads become gathers); untouched lanes keep their exact bits.
struct FastParams {
  const float* knots1;
  const float* knots2;
  std::uint32_t lo1, hi1, lo2, hi2;
  std::uint32_t skip_bits;
  int tc[3];  // table channel of lane c (BGR8: lane 0 is blue)
  float a[3], b[3], ratio[3];
  float floor, inverse_floor;
};

// Float images: one pixel per step with 4-lane vectors (GCC/Clang vector extensions, any target):
// both knots of a pixel's Γ are one 16-byte load each (r, g, b, 0), instead of six gathers.
typedef float V4f __attribute__((vector_size(16)));
typedef std::uint32_t V4u __attribute__((vector_size(16)));

// Two passes over a block of ≤ kChunk pixels that stays in L1: (1) per pixel, Γ from the table as
// one 4-lane vector, K and the lane mask stored interleaved like the pixels (16-byte stores at a
// stride of kC floats; the buffers have one pixel of slack); (2) a flat, auto-vectorised loop over
// all lanes: out = on ? B + (in − A)·K : in, with A and B as per-lane patterns.
// Passes A and B, shared by the float and 8-bit blocks (inlined into each SIMD clone).
// Pass A (vectorised): per pixel the process flag and, per table, the knot index and weight.
// Returns how many pixels of the block are processed, so blocks where all are (or none is) skip
// the per-lane keep logic.
template <RenderOp kOp, bool kMask, typename T>
[[gnu::always_inline]] inline int pass_a(const FastParams& q, const std::uint32_t* __restrict d,
                                         const std::uint8_t* __restrict m, const T* __restrict in,
                                         int n, int lanes_per_px, Block& blk) {
  // The next block's pixels and depths are requested now, while this one computes.
  for (int o = 0; o < lanes_per_px * n; o += 16) __builtin_prefetch(in + lanes_per_px * n + o);
  for (int o = 0; o < n; o += 16) __builtin_prefetch(d + n + o);
  std::uint32_t* __restrict need = blk.need;
  std::uint32_t* __restrict j1 = blk.j1;
  std::uint32_t* __restrict j2 = blk.j2;
  float* __restrict f1 = blk.f1;
  float* __restrict f2 = blk.f2;
  constexpr std::uint32_t kFrac = (1u << GammaTable::kShift) - 1;
  constexpr float kScale = 1.0f / (1u << GammaTable::kShift);
  std::uint32_t count = 0;
  for (int i = 0; i < n; ++i) {
    const std::uint32_t s = d[i];
    std::uint32_t on = (s > q.skip_bits) & (s < kInfBits);
    if (kMask) on &= (m[i] != 0);
    count += on;
    need[i] = 0u - on;
    std::uint32_t c = s > q.lo1 ? s : q.lo1;
    c = (c < q.hi1 ? c : q.hi1) - q.lo1;
    j1[i] = (c >> GammaTable::kShift) * 4;
    f1[i] = static_cast<float>(static_cast<int>(c & kFrac)) * kScale;
    if (kOp == RenderOp::Transfer) {
      std::uint32_t c2 = s > q.lo2 ? s : q.lo2;
      c2 = (c2 < q.hi2 ? c2 : q.hi2) - q.lo2;
      j2[i] = (c2 >> GammaTable::kShift) * 4;
      f2[i] = static_cast<float>(static_cast<int>(c2 & kFrac)) * kScale;
    }
  }
  return static_cast<int>(count);
}

// Pass B (per pixel, 4 lanes): Γ from the two knots, K and C0 = B − A·K, stored interleaved like
// the pixels (16-byte stores at a stride of kC lanes; the buffers have a pixel of slack).
// B + (I − A)·K = I·K + C0. Unless kAll, lanes left alone get K = the NaN pattern kKeep (never a
// value of K), which pass C turns back into the lane's own bits (alpha is always left alone).
template <RenderOp kOp, int kC, bool kBgr, bool kAll>
[[gnu::always_inline]] inline void pass_b(const FastParams& q, int n, Block& blk) {
  const V4f ratio = {q.ratio[0], q.ratio[1], q.ratio[2], 1.0f};
  const V4f floor_v = {q.floor, q.floor, q.floor, q.floor};
  const V4f inv_floor = {q.inverse_floor, q.inverse_floor, q.inverse_floor, q.inverse_floor};
  const V4f tiny = {FLT_MIN, FLT_MIN, FLT_MIN, FLT_MIN};
  const V4u color_lanes = {~0u, ~0u, ~0u, 0u};
  const V4f a_v = {q.a[0], q.a[1], q.a[2], 0.0f};
  const V4f b_v = {q.b[0], q.b[1], q.b[2], 0.0f};
  const V4u keep = {kKeepBits, kKeepBits, kKeepBits, kKeepBits};
  const std::uint32_t* __restrict need = blk.need;
  const std::uint32_t* __restrict j1 = blk.j1;
  const std::uint32_t* __restrict j2 = blk.j2;
  const float* __restrict f1 = blk.f1;
  const float* __restrict f2 = blk.f2;
  float* __restrict kb = blk.k;
  float* __restrict cb = blk.c0;
  const float* __restrict knots1 = q.knots1;
  const float* __restrict knots2 = q.knots2;
  for (int i = 0; i < n; ++i) {
    V4f a0, a1;
    std::memcpy(&a0, knots1 + j1[i], 16);
    std::memcpy(&a1, knots1 + j1[i] + 4, 16);
    V4f g = a0 + f1[i] * (a1 - a0);
    if (kBgr) g = V4f{g[2], g[1], g[0], g[3]};  // table (r, g, b) → memory lanes (b, g, r)
    V4f k;
    if (kOp == RenderOp::Apply) {
      k = g;
    } else if (kOp == RenderOp::Remove) {
      k = 1.0f / (g > floor_v ? g : floor_v);
    } else {
      V4f b0, b1;
      std::memcpy(&b0, knots2 + j2[i], 16);
      std::memcpy(&b1, knots2 + j2[i] + 4, 16);
      V4f g2 = b0 + f2[i] * (b1 - b0);
      if (kBgr) g2 = V4f{g2[2], g2[1], g2[0], g2[3]};
      const V4f q21 = g2 / (g > tiny ? g : tiny);
      k = ratio * (q21 < inv_floor ? q21 : inv_floor);
    }
    const V4f c0 = b_v - a_v * k;
    if (kAll) {
      std::memcpy(kb + kC * i, &k, 16);
    } else {
      V4u kbits;
      std::memcpy(&kbits, &k, 16);
      const V4u on = color_lanes & need[i];
      kbits = (kbits & on) | (keep & ~on);
      std::memcpy(kb + kC * i, &kbits, 16);
    }
    std::memcpy(cb + kC * i, &c0, 16);
  }
}

// Pass C (vectorised over all lanes): out = K ≠ kKeep ? I·K + C0 : I, bit-exact where kept.
template <RenderOp kOp, bool kAll>
[[gnu::always_inline]] inline void pass_c_float(const float* __restrict in, float* __restrict out,
                                                int lanes, const Block& blk) {
  const float* __restrict kb = blk.k;
  const float* __restrict cb = blk.c0;
  for (int j = 0; j < lanes; ++j) {
    const float v = in[j];
    const float kj = kb[j];
    float r = v * kj + cb[j];
    if (kOp != RenderOp::Apply) r = r > 0.0f ? r : 0.0f;
    if (kAll) {
      out[j] = r;
    } else {
      std::uint32_t rb, vb, kjb;
      std::memcpy(&rb, &r, 4);
      std::memcpy(&vb, &v, 4);
      std::memcpy(&kjb, &kj, 4);
      const std::uint32_t on = 0u - static_cast<std::uint32_t>(kjb != kKeepBits);
      const std::uint32_t o = (rb & on) | (vb & ~on);
      std::memcpy(out + j, &o, 4);
    }
  }
}

// Apply, RGB float, every pixel of the block processed: passes B and C in one loop over 8 pixels
// = 24 lanes (three 8-lane vectors), with nothing stored between them. Γ is interpolated for two
// pixels per vector (r, g, b, ·, r, g, b, ·), straight from the knots (two 16-byte loads per knot
// pair), then packed like the pixels by two-vector shuffles; then C0 = B − A·K and out = I·K + C0.
// The same operations on the same values as pass_b + pass_c_float, so the same bits. With kStream
// (large out-of-place outputs) the output is written with streaming stores — no read-for-ownership
// of lines that are only overwritten — 16-byte aligned from the first pixel where that holds.
typedef float V8f __attribute__((vector_size(32)));
typedef std::uint32_t V8u __attribute__((vector_size(32)));

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define AERIAL_STREAM_STORES 1
#else
#define AERIAL_STREAM_STORES 0
#endif

// (By reference: V8f values never cross a call boundary, so the baseline clone keeps its ABI.)
[[gnu::always_inline]] inline void load8(V8f& v, const float* p) { std::memcpy(&v, p, 32); }

template <bool kStream>
[[gnu::always_inline]] inline void store8(float* p, const V8f& v) {
#if AERIAL_STREAM_STORES
  if (kStream) {
    const V4f lo = __builtin_shufflevector(v, v, 0, 1, 2, 3);
    const V4f hi = __builtin_shufflevector(v, v, 4, 5, 6, 7);
    __builtin_ia32_movntps(p, lo);
    __builtin_ia32_movntps(p + 4, hi);
    return;
  }
#endif
  std::memcpy(p, &v, 32);
}

// Γ of pixels (i, i + 1) as (r, g, b, ·, r, g, b, ·); f2 = (f_i ×4, f_i+1 ×4).
[[gnu::always_inline]] inline void gamma_pair(V8f& g, const float* __restrict knots,
                                              std::uint32_t ju, std::uint32_t jw, const V8f& f2) {
  V4f u0, u1, w0, w1;
  std::memcpy(&u0, knots + ju, 16);
  std::memcpy(&u1, knots + ju + 4, 16);
  std::memcpy(&w0, knots + jw, 16);
  std::memcpy(&w1, knots + jw + 4, 16);
  const V8f lo = __builtin_shufflevector(u0, w0, 0, 1, 2, 3, 4, 5, 6, 7);
  const V8f hi = __builtin_shufflevector(u1, w1, 0, 1, 2, 3, 4, 5, 6, 7);
  g = lo + f2 * (hi - lo);
}

// Its own (cloned) function, so block_float's other paths keep their code. kBlend: some pixels of
// the block are left alone (blk.need = 0): they get their input bits back through a per-lane
// select, so a block with scattered geometry costs the same as a full one instead of taking the
// K/C0 buffer passes (which made 30 % scattered geometry slower than full geometry).
template <bool kStream, bool kBlend>
AERIAL_SIMD_CLONES void apply_rgb_all(const FastParams& q, const float* __restrict in,
                                      float* __restrict out, int n, const Block& blk) {
  const std::uint32_t* __restrict j1 = blk.j1;
  const float* __restrict f1 = blk.f1;
  const std::uint32_t* __restrict need = blk.need;
  const float* __restrict knots = q.knots1;
  // One pixel, lane by lane (head and tail).
  auto pixel = [&](int i) {
    if (kBlend && need[i] == 0) {
      for (int c = 0; c < 3; ++c) out[3 * i + c] = in[3 * i + c];
      return;
    }
    const float* k0 = knots + j1[i];
    for (int c = 0; c < 3; ++c) {
      const int j = 3 * i + c;
      const float k = k0[c] + f1[i] * (k0[4 + c] - k0[c]);
      const float c0 = q.b[c] - q.a[c] * k;
      out[j] = in[j] * k + c0;
    }
  };
  int i = 0;
  if (kStream)
    while (i < n && (reinterpret_cast<std::uintptr_t>(out + 3 * i) & 15) != 0) pixel(i++);
  const V8f av[3] = {{q.a[0], q.a[1], q.a[2], q.a[0], q.a[1], q.a[2], q.a[0], q.a[1]},
                     {q.a[2], q.a[0], q.a[1], q.a[2], q.a[0], q.a[1], q.a[2], q.a[0]},
                     {q.a[1], q.a[2], q.a[0], q.a[1], q.a[2], q.a[0], q.a[1], q.a[2]}};
  const V8f bv[3] = {{q.b[0], q.b[1], q.b[2], q.b[0], q.b[1], q.b[2], q.b[0], q.b[1]},
                     {q.b[2], q.b[0], q.b[1], q.b[2], q.b[0], q.b[1], q.b[2], q.b[0]},
                     {q.b[1], q.b[2], q.b[0], q.b[1], q.b[2], q.b[0], q.b[1], q.b[2]}};
  for (; i + 8 <= n; i += 8) {
    V8f f8;
    load8(f8, f1 + i);
    V8f g0, g1, g2, g3;
    gamma_pair(g0, knots, j1[i], j1[i + 1],
               __builtin_shufflevector(f8, f8, 0, 0, 0, 0, 1, 1, 1, 1));
    gamma_pair(g1, knots, j1[i + 2], j1[i + 3],
               __builtin_shufflevector(f8, f8, 2, 2, 2, 2, 3, 3, 3, 3));
    gamma_pair(g2, knots, j1[i + 4], j1[i + 5],
               __builtin_shufflevector(f8, f8, 4, 4, 4, 4, 5, 5, 5, 5));
    gamma_pair(g3, knots, j1[i + 6], j1[i + 7],
               __builtin_shufflevector(f8, f8, 6, 6, 6, 6, 7, 7, 7, 7));
    // Packed like the pixels: lanes (r0 g0 b0 r1 g1 b1 r2 g2), (b2 … r5), (g5 … b7).
    const V8f k[3] = {__builtin_shufflevector(g0, g1, 0, 1, 2, 4, 5, 6, 8, 9),
                      __builtin_shufflevector(g1, g2, 2, 4, 5, 6, 8, 9, 10, 12),
                      __builtin_shufflevector(g2, g3, 5, 6, 8, 9, 10, 12, 13, 14)};
    const int j = 3 * i;
    V8u keep[3];
    if (kBlend) {
      V8u nv;
      std::memcpy(&nv, need + i, 32);
      // Per lane, the pixel's need flag, laid out like the pixels (3 lanes per pixel).
      keep[0] = __builtin_shufflevector(nv, nv, 0, 0, 0, 1, 1, 1, 2, 2);
      keep[1] = __builtin_shufflevector(nv, nv, 2, 3, 3, 3, 4, 4, 4, 5);
      keep[2] = __builtin_shufflevector(nv, nv, 5, 5, 6, 6, 6, 7, 7, 7);
    }
    for (int v = 0; v < 3; ++v) {
      const V8f c0 = bv[v] - av[v] * k[v];
      V8f px;
      load8(px, in + j + 8 * v);
      V8f r = px * k[v] + c0;
      if (kBlend) {
        V8u rb, pb;
        std::memcpy(&rb, &r, 32);
        std::memcpy(&pb, &px, 32);
        rb = (rb & keep[v]) | (pb & ~keep[v]);
        std::memcpy(&r, &rb, 32);
      }
      store8<kStream>(out + j + 8 * v, r);
    }
  }
  for (; i < n; ++i) pixel(i);
}

template <RenderOp kOp, int kC, bool kMask>
AERIAL_SIMD_CLONES void block_float(const FastParams& q, const std::uint32_t* __restrict d,
                                    const std::uint8_t* __restrict m, const float* __restrict in,
                                    float* __restrict out, int n, Block& blk, bool stream) {
  const int count = pass_a<kOp, kMask>(q, d, m, in, n, kC, blk);
  if (count == 0) {
    std::memcpy(out, in, sizeof(float) * kC * n);
  } else if (kOp == RenderOp::Apply && kC == 3 && count == n) {
    if (stream)
      apply_rgb_all<true, false>(q, in, out, n, blk);
    else
      apply_rgb_all<false, false>(q, in, out, n, blk);
  } else if (kOp == RenderOp::Apply && kC == 3) {
    if (stream)
      apply_rgb_all<true, true>(q, in, out, n, blk);
    else
      apply_rgb_all<false, true>(q, in, out, n, blk);
  } else if (kC == 3 && count == n) {
    pass_b<kOp, kC, false, true>(q, n, blk);
    pass_c_float<kOp, true>(in, out, kC * n, blk);
  } else {
    pass_b<kOp, kC, false, false>(q, n, blk);
    pass_c_float<kOp, false>(in, out, kC * n, blk);
  }
}

// 8-bit: pass C decodes each lane through the 256-entry table, applies I·K + C0 and re-encodes
// exactly (srgb_codec.hpp); kept lanes take their byte back.
template <RenderOp kOp, int kC, bool kSrgb, bool kBgr, bool kMask>
AERIAL_SIMD_CLONES void block_u8(const FastParams& q, const std::uint32_t* __restrict d,
                                 const std::uint8_t* __restrict m,
                                 const std::uint8_t* __restrict in, std::uint8_t* __restrict out,
                                 int n, Block& blk, const float* __restrict dec,
                                 const SrgbEncodeTable* __restrict enc) {
  const int count = pass_a<kOp, kMask>(q, d, m, in, n, kC, blk);
  const int lanes = kC * n;
  if (count == 0) {
    std::memcpy(out, in, lanes);
    return;
  }
  pass_b<kOp, kC, kBgr, false>(q, n, blk);
  const float* __restrict kb = blk.k;
  const float* __restrict cb = blk.c0;
  for (int j = 0; j < lanes; ++j) {
    const std::uint8_t raw = in[j];
    const float kj = kb[j];
    const float r = dec[raw] * kj + cb[j];
    const std::uint8_t code = kSrgb ? srgb_encode_fast(*enc, r) : linear_encode_u8(r);
    std::uint32_t kjb;
    std::memcpy(&kjb, &kj, 4);
    out[j] = kjb != kKeepBits ? code : raw;
  }
}

template <RenderOp kOp, int kC, bool kFloat, bool kSrgb>
void fused_rows(const Plan& p, int y_begin, int y_end, Block& blk) {
  const std::int64_t px_bytes = kFloat ? 4 * kC : kC;
  const float* dec = kSrgb ? srgb_decode_table().data() : linear_u8_table().data();
  const SrgbEncodeTable* enc = &srgb_encode_table();
  FastParams q;
  q.knots1 = p.from->table.knots();
  q.lo1 = p.from->table.lo_bits();
  q.hi1 = p.from->table.hi_bits();
  const GammaTable& t2 = kOp == RenderOp::Transfer ? p.to->table : p.from->table;
  q.knots2 = t2.knots();
  q.lo2 = t2.lo_bits();
  q.hi2 = t2.hi_bits();
  q.skip_bits = float_bits(p.skip_m);
  for (int c = 0; c < 3; ++c) {  // lane l holds channel c where p.lane[c] == l
    const int l = p.lane[c];
    q.tc[l] = c;
    q.a[l] = p.airlight[c];
    q.b[l] = kOp == RenderOp::Transfer ? p.target[c] : p.airlight[c];
    q.ratio[l] = p.ratio[c];
  }
  q.floor = p.gamma_floor;
  q.inverse_floor = p.inverse_floor;
  const int w = p.src->width;
  // In place, each block is first copied to L1 so the kernel's in and out never alias.
  unsigned char* scratch = reinterpret_cast<unsigned char*>(blk.scratch);
  constexpr int kScratchPx = kChunk;
  const bool stream = AERIAL_STREAM_STORES && kFloat && !p.in_place &&
                      static_cast<std::int64_t>(w) * p.src->height * px_bytes >= kStreamBytes;
  for (int y = y_begin; y < y_end; ++y) {
    const unsigned char* srow = p.src->row<const unsigned char>(y);
    unsigned char* drow = p.dst->row<unsigned char>(y);
    if (y < p.y0 || y >= p.y1) {
      if (!p.in_place) std::memcpy(drow, srow, w * px_bytes);
      continue;
    }
    if (!p.in_place) {
      std::memcpy(drow, srow, p.x0 * px_bytes);
      std::memcpy(drow + p.x1 * px_bytes, srow + p.x1 * px_bytes, (w - p.x1) * px_bytes);
    }
    const std::uint32_t* d = p.depth->row<const std::uint32_t>(y);
    const std::uint8_t* m = p.mask ? p.mask->row<const std::uint8_t>(y) : nullptr;
    for (int x = p.x0; x < p.x1;) {
      const int n = p.in_place ? std::min(kScratchPx, p.x1 - x) : p.x1 - x;
      const unsigned char* in = srow + x * px_bytes;
      if (p.in_place) {
        std::memcpy(scratch, in, n * px_bytes);
        in = scratch;
      }
      if constexpr (kFloat) {
        const float* fin = reinterpret_cast<const float*>(in);
        float* fout = reinterpret_cast<float*>(drow + x * px_bytes);
        for (int b0 = 0; b0 < n; b0 += kChunk) {
          const int bn = std::min(kChunk, n - b0);
          if (m)
            block_float<kOp, kC, true>(q, d + x + b0, m + x + b0, fin + kC * b0, fout + kC * b0, bn,
                                       blk, stream);
          else
            block_float<kOp, kC, false>(q, d + x + b0, nullptr, fin + kC * b0, fout + kC * b0, bn,
                                        blk, stream);
        }
      } else {
        const std::uint8_t* bin = in;
        std::uint8_t* bout = drow + x * px_bytes;
        for (int b0 = 0; b0 < n; b0 += kChunk) {
          const int bn = std::min(kChunk, n - b0);
          const std::uint8_t* mi = m ? m + x + b0 : nullptr;
          const std::uint8_t* i8 = bin + kC * b0;
          std::uint8_t* o8 = bout + kC * b0;
          if (kC == 3 && p.lane[0] == 2) {  // BGR8
            if (m)
              block_u8<kOp, kC, kSrgb, true, true>(q, d + x + b0, mi, i8, o8, bn, blk, dec, enc);
            else
              block_u8<kOp, kC, kSrgb, true, false>(q, d + x + b0, mi, i8, o8, bn, blk, dec, enc);
          } else {
            if (m)
              block_u8<kOp, kC, kSrgb, false, true>(q, d + x + b0, mi, i8, o8, bn, blk, dec, enc);
            else
              block_u8<kOp, kC, kSrgb, false, false>(q, d + x + b0, mi, i8, o8, bn, blk, dec, enc);
          }
        }
      }
      x += n;
    }
  }
#if AERIAL_STREAM_STORES
  if (stream) __builtin_ia32_sfence();  // streaming stores visible before the call returns
#endif
}

using RowsFn = void (*)(const Plan&, int, int, Block&);

template <RenderOp kOp>
RowsFn pick_rows(PixelFormat f, Transfer tr, bool fast) {
  const bool srgb = tr == Transfer::Srgb;
  if (fast) {
    switch (f) {
      case PixelFormat::RGB8:
      case PixelFormat::BGR8:
        return srgb ? fused_rows<kOp, 3, false, true> : fused_rows<kOp, 3, false, false>;
      case PixelFormat::RGBA8:
        return srgb ? fused_rows<kOp, 4, false, true> : fused_rows<kOp, 4, false, false>;
      case PixelFormat::RGB32F:
        return fused_rows<kOp, 3, true, false>;
      case PixelFormat::RGBA32F:
        return fused_rows<kOp, 4, true, false>;
      default:
        return nullptr;
    }
  }
  switch (f) {
    case PixelFormat::RGB8:
    case PixelFormat::BGR8:
      return srgb ? render_rows<kOp, 3, false, true> : render_rows<kOp, 3, false, false>;
    case PixelFormat::RGBA8:
      return srgb ? render_rows<kOp, 4, false, true> : render_rows<kOp, 4, false, false>;
    case PixelFormat::RGB32F:
      return render_rows<kOp, 3, true, false>;
    case PixelFormat::RGBA32F:
      return render_rows<kOp, 4, true, false>;
    default:
      return nullptr;
  }
}

// Rows [begin, end) of `count` split into `parts` nearly equal pieces.
void split(int begin, int end, int parts, int i, int* b, int* e) {
  const std::int64_t n = end - begin;
  *b = begin + static_cast<int>(n * i / parts);
  *e = begin + static_cast<int>(n * (i + 1) / parts);
}

class ScanBody : public cv::ParallelLoopBody {
 public:
  ScanBody(const Plan& p, StripeScan* out, int stripes) : p_(p), out_(out), stripes_(stripes) {}
  void operator()(const cv::Range& r) const override {
    for (int i = r.start; i < r.end; ++i) {
      int b, e;
      split(0, p_.src->height, stripes_, i, &b, &e);
      scan_rows(p_, b, e, out_[i]);
    }
  }

 private:
  const Plan& p_;
  StripeScan* out_;
  int stripes_;
};

class RenderBody : public cv::ParallelLoopBody {
 public:
  RenderBody(const Plan& p, RowsFn fn, int stripes) : p_(p), fn_(fn), stripes_(stripes) {}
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
  }

 private:
  const Plan& p_;
  RowsFn fn_;
  int stripes_;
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
    for (int k = 0; k < stripes; ++k) workers.emplace_back([&body, k] { body(cv::Range(k, k + 1)); });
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
  // ---- validate everything before touching a pixel ----
  check_view(src, "src");
  check_view(dst, "dst");
  check_view(depth, "depth");
  switch (src.format) {
    case PixelFormat::RGB8:
    case PixelFormat::RGBA8:
    case PixelFormat::BGR8:
    case PixelFormat::RGB32F:
    case PixelFormat::RGBA32F:
      break;
    default:
      fail(ErrorKind::Unsupported, "src.format = ", format_name(src.format),
           ": expected RGB8, RGBA8, BGR8, RGB32F or RGBA32F");
  }
  if (is_float(src.format) && src.transfer != Transfer::Linear)
    fail(ErrorKind::Unsupported, "src.transfer = sRGB for ", format_name(src.format),
         ": float images must be linear");
  if (dst.format != src.format)
    fail(ErrorKind::InvalidArgument, "dst.format = ", format_name(dst.format),
         ": must match src.format = ", format_name(src.format));
  if (!is_float(src.format) && dst.transfer != src.transfer)
    fail(ErrorKind::InvalidArgument, "dst.transfer = ", static_cast<int>(dst.transfer),
         ": must match src.transfer = ", static_cast<int>(src.transfer));
  check_same_size(dst, src, "dst");
  if (depth.format != PixelFormat::R32F)
    fail(ErrorKind::InvalidArgument, "depth.format = ", format_name(depth.format),
         ": expected R32F (metres)");
  check_same_size(depth, src, "depth");
  const bool in_place = dst.data == src.data && dst.stride_bytes == src.stride_bytes;
  if (!in_place && overlaps(src, dst))
    fail(ErrorKind::InvalidArgument,
         "dst overlaps src without being the same view: "
         "pass dst = src for in-place rendering or separate memory");
  if (overlaps(depth, dst)) fail(ErrorKind::InvalidArgument, "dst overlaps depth");
  if (o.mask) {
    check_view(*o.mask, "mask");
    if (o.mask->format != PixelFormat::R8)
      fail(ErrorKind::InvalidArgument, "mask.format = ", format_name(o.mask->format),
           ": expected R8");
    check_same_size(*o.mask, src, "mask");
    if (overlaps(*o.mask, dst)) fail(ErrorKind::InvalidArgument, "dst overlaps mask");
  }
  if (op == RenderOp::Transfer && to == nullptr)
    fail(ErrorKind::InvalidArgument, "to is NULL: transfer needs a destination atmosphere");
  check_airlight(o.airlight_rgb, "airlight_rgb", op == RenderOp::Transfer);
  if (op == RenderOp::Transfer) check_airlight(o.target_airlight_rgb, "target_airlight_rgb", false);
  if (op != RenderOp::Apply && !(o.remove_gamma_floor > 0.0 && o.remove_gamma_floor <= 1.0))
    fail(ErrorKind::InvalidArgument, "remove_gamma_floor = ", o.remove_gamma_floor,
         ": must be in (0, 1]");
  const bool ring = o.airlight_ring_rgb != nullptr || o.airlight_ring_count != 0;
  if (ring) {
    if (op == RenderOp::Transfer)
      fail(ErrorKind::Unsupported,
           "airlight_ring_rgb: transfer takes one airlight per atmosphere "
           "(airlight_rgb, target_airlight_rgb); pass airlight_ring_rgb = NULL");
    if (o.airlight_ring_rgb == nullptr)
      fail(ErrorKind::InvalidArgument,
           "airlight_ring_rgb is NULL with airlight_ring_count = ", o.airlight_ring_count);
    if (o.airlight_ring_count < 1 || o.airlight_ring_count > 65536)
      fail(ErrorKind::InvalidArgument, "airlight_ring_count = ", o.airlight_ring_count,
           ": must be in [1, 65536]");
    for (int i = 0; i < 3 * o.airlight_ring_count; ++i)
      if (!(o.airlight_ring_rgb[i] >= 0.0f && o.airlight_ring_rgb[i] <= FLT_MAX))
        fail(ErrorKind::InvalidArgument, "airlight_ring_rgb[", i, "] = ", o.airlight_ring_rgb[i],
             ": must be finite and ≥ 0");
    if (o.view_azimuth == nullptr)
      fail(ErrorKind::InvalidArgument,
           "view_azimuth is NULL: the airlight ring needs each "
           "pixel's view azimuth (R32F, rad)");
    check_view(*o.view_azimuth, "view_azimuth");
    if (o.view_azimuth->format != PixelFormat::R32F)
      fail(ErrorKind::InvalidArgument,
           "view_azimuth.format = ", format_name(o.view_azimuth->format), ": expected R32F (rad)");
    check_same_size(*o.view_azimuth, src, "view_azimuth");
    if (overlaps(*o.view_azimuth, dst))
      fail(ErrorKind::InvalidArgument, "dst overlaps view_azimuth");
  }
  if (thread_count < 1 || thread_count > 1024)
    fail(ErrorKind::InvalidArgument, "thread_count = ", thread_count, ": must be in [1, 1024]");

  // ---- plan ----
  Plan p{};
  p.op = op;
  p.from = &from;
  p.to = to;
  p.src = &src;
  p.depth = &depth;
  p.dst = &dst;
  p.mask = o.mask;
  p.azimuth = ring ? o.view_azimuth : nullptr;
  p.ring = ring ? o.airlight_ring_rgb : nullptr;
  p.ring_count = ring ? o.airlight_ring_count : 0;
  p.exact = o.exact;
  p.in_place = in_place;
  p.gamma_floor = static_cast<float>(o.remove_gamma_floor);
  p.inverse_floor = static_cast<float>(1.0 / o.remove_gamma_floor);
  for (int c = 0; c < 3; ++c) {
    p.airlight[c] = static_cast<float>(o.airlight_rgb[c]);
    p.target[c] = static_cast<float>(o.target_airlight_rgb[c]);
    p.ratio[c] = op == RenderOp::Transfer
                     ? static_cast<float>(o.target_airlight_rgb[c] / o.airlight_rgb[c])
                     : 1.0f;
  }
  const bool bgr = src.format == PixelFormat::BGR8;
  p.lane[0] = bgr ? 2 : 0;
  p.lane[1] = 1;
  p.lane[2] = bgr ? 0 : 2;
  p.channels = channel_count(src.format);

  double skip = from.skip_distance_m;
  if (op == RenderOp::Transfer) {
    const bool same_airlight = o.airlight_rgb == o.target_airlight_rgb;
    skip = same_airlight ? std::min(skip, to->skip_distance_m) : 0.0;
  }
  float skip_f = static_cast<float>(skip);
  if (skip_f > skip) skip_f = std::nextafter(skip_f, 0.0f);  // never skip past the exact bound
  p.skip_m = std::isfinite(skip_f) ? skip_f : FLT_MAX;
  p.floor_m = kInf;
  if (op != RenderOp::Apply) {
    // Beyond floor_m the clamp acts: remove: min_c Γ_c < floor; transfer: max_c Γ²_c/Γ¹_c >
    // 1/floor. Found from the Γ the kernel uses (table or exact) by bisection (Γ and Γ¹/Γ²
    // non-increasing).
    const GammaTable& t1 = from.table;
    const GammaTable* t2 = op == RenderOp::Transfer ? &to->table : nullptr;
    const bool exact = o.exact;
    auto gamma_of = [&](const RenderAtmosphere& a, const GammaTable& t, double s) {
      if (exact) return a.gamma_exact(s);
      float g[3];
      t.lookup(static_cast<float>(s), g);
      return std::array<double, 3>{g[0], g[1], g[2]};
    };
    auto clamped_quantity = [&](double s) {
      std::array<double, 3> g = gamma_of(from, t1, s);
      if (t2 != nullptr) {
        const std::array<double, 3> g2 = gamma_of(*to, *t2, s);
        for (int c = 0; c < 3; ++c) g[c] = g[c] / std::max(g2[c], 1e-300);
      }
      return g;
    };
    const double fd = distance_where_gamma_falls_below(clamped_quantity, o.remove_gamma_floor);
    p.floor_m = std::isfinite(fd) ? static_cast<float>(fd) : kInf;
  }

  const int height = src.height;
  const int stripes = std::max(1, std::min({thread_count, height, kMaxStripes}));

  // ---- scan ----
  StripeScan scans[kMaxStripes];
  run_parallel(ScanBody(p, scans, stripes), stripes);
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
  report.skip_distance_m = skip;
  report.pixels_below_floor = total.below;
  if (total.need == 0) {
    p.x0 = p.x1 = 0;
    p.y0 = p.y1 = 0;
  } else {
    p.x0 = total.x0, p.x1 = total.x1, p.y0 = total.y0, p.y1 = total.y1;
  }
  if (total.need == 0 && in_place) return report;

  // ---- render ----
  const bool fast = !p.exact && p.ring == nullptr;
  RowsFn fn = op == RenderOp::Apply ? pick_rows<RenderOp::Apply>(src.format, src.transfer, fast)
              : op == RenderOp::Remove
                  ? pick_rows<RenderOp::Remove>(src.format, src.transfer, fast)
                  : pick_rows<RenderOp::Transfer>(src.format, src.transfer, fast);
  run_parallel(RenderBody(p, fn, stripes), stripes);
  return report;
}

namespace {
int threads_of(const Context& context, const RenderOptions& o) {
  if (o.thread_count < 0 || o.thread_count > 1024)
    fail(ErrorKind::InvalidArgument, "thread_count = ", o.thread_count, ": must be in [0, 1024]");
  return o.thread_count > 0 ? o.thread_count : context.thread_count();
}
}  // namespace

RenderReport apply_aerial_perspective(const Context& context, const Atmosphere& atmosphere,
                                      const ImageView& src, const ImageView& depth,
                                      const ImageView& dst, const RenderOptions& options) {
  const int threads = threads_of(context, options);
  auto a = context.render_cache().get(context.response(), atmosphere);
  return render_aerial_perspective(RenderOp::Apply, *a, nullptr, src, depth, dst, options, threads);
}

RenderReport remove_aerial_perspective(const Context& context, const Atmosphere& atmosphere,
                                       const ImageView& src, const ImageView& depth,
                                       const ImageView& dst, const RenderOptions& options) {
  const int threads = threads_of(context, options);
  auto a = context.render_cache().get(context.response(), atmosphere);
  return render_aerial_perspective(RenderOp::Remove, *a, nullptr, src, depth, dst, options,
                                   threads);
}

RenderReport transfer_aerial_perspective(const Context& context, const Atmosphere& from,
                                         const Atmosphere& to, const ImageView& src,
                                         const ImageView& depth, const ImageView& dst,
                                         const RenderOptions& options) {
  const int threads = threads_of(context, options);
  auto a = context.render_cache().get(context.response(), from);
  auto b = context.render_cache().get(context.response(), to);
  return render_aerial_perspective(RenderOp::Transfer, *a, b.get(), src, depth, dst, options,
                                   threads);
}

}  // namespace aerial
