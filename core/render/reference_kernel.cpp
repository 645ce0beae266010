#include "core/render/reference_kernel.hpp"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <limits>

#include "core/common/srgb.hpp"
#include "core/render/srgb_codec.hpp"

namespace aerial::render {
namespace reference {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kTwoPi = 6.283185307179586;

}  // namespace

#include "core/render/depth_scan.inc"

namespace {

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

// ---- the flat per-lane update I' = on ? I·K + (B − A·K) : I ------------------------------------
// Returns the pixels written as FLT_MAX: a processed lane whose result is not finite from a finite
// input is redone by overflow_lane (render_plan.hpp), as the fast kernels' fix_overflow does.
template <RenderOp kOp>
std::int64_t update_float(const float* in, float* out, const Block& blk, int lanes, int kC) {
  const float* k = blk.k;
  const float* a = blk.a;
  const float* b = blk.b;
  const std::uint8_t* on = blk.on;
  std::int64_t overflowed = 0;
  int last = -1;  // the last pixel counted
  for (int j = 0; j < lanes; ++j) {
    const float v = in[j];
    // I·K + (B − A·K): the fast kernels' operations in their order, so the same bits.
    float r = v * k[j] + (b[j] - a[j] * k[j]);
    if (kOp != RenderOp::Apply) {
      if (on[j] && !std::isfinite(r) && std::isfinite(v)) {
        bool over = false;
        r = overflow_lane(v, k[j], a[j], b[j], &over);
        if (over && j / kC != last) ++overflowed, last = j / kC;
      }
      r = r > 0.0f ? r : 0.0f;  // NaN → 0, as the fast kernels
    }
    out[j] = on[j] ? r : v;
  }
  return overflowed;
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
    const float r = decode[v] * k[j] + (b[j] - a[j] * k[j]);
    const std::uint8_t code = kSrgb ? srgb_encode_fast(enc, r) : linear_encode_u8(r);
    out[j] = on[j] ? code : v;
  }
}

template <RenderOp kOp, int kC, bool kFloat, bool kSrgb>
void render_rows(const Plan& p, int y_begin, int y_end, Block& blk) {
  const int lanes_per_px = kC;
  const std::int64_t px_bytes = kFloat ? 4 * kC : kC;
  const float* decode = kSrgb ? srgb_decode_table().data() : linear_u8_decode_table();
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
        blk.overflowed +=
            update_float<kOp>(reinterpret_cast<const float*>(srow) + x * kC,
                              reinterpret_cast<float*>(drow) + x * kC, blk, lanes, kC);
      } else {
        update_u8<kSrgb>(srow + x * kC, drow + x * kC, blk, lanes, decode, enc);
      }
    }
  }
}

template <RenderOp kOp>
RowsFn pick(PixelFormat f, Transfer tr) {
  const bool srgb = tr == Transfer::Srgb;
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

RowsFn rows(RenderOp op, PixelFormat f, Transfer tr) {
  return op == RenderOp::Apply    ? pick<RenderOp::Apply>(f, tr)
         : op == RenderOp::Remove ? pick<RenderOp::Remove>(f, tr)
                                  : pick<RenderOp::Transfer>(f, tr);
}

void encode_u8(const float* in, std::uint8_t* out, std::int64_t n, Transfer transfer) {
  encode_u8_scalar(in, out, n, transfer == Transfer::Srgb);
}

}  // namespace
}  // namespace reference

const KernelSet& reference_kernels() {
  static const KernelSet set{"reference", reference::scan_rows, reference::rows,
                             reference::encode_u8};
  return set;
}

}  // namespace aerial::render
