// The fast kernels (render_plan.hpp) for the table path (no exact Γ, no airlight ring): one
// pass per block of pixels written to vectorise, bit-identical to the reference kernel
// (reference_kernel.hpp). This file is included by fast_kernels_<isa>.cpp, each of which compiles
// it for one instruction set inside its own namespace, with every header it needs included before
// (kernel_dispatch.cpp picks one at run time). Everything defined here has internal linkage or
// lives in that namespace, so no inline function compiled for a wider instruction set can be
// picked by the linker for code that runs on a narrower one.

#include "core/render/depth_scan.inc"

namespace {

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
void apply_rgb_all(const FastParams& q, const float* __restrict in,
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
void block_float(const FastParams& q, const std::uint32_t* __restrict d,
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
void block_u8(const FastParams& q, const std::uint32_t* __restrict d,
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
  const float* dec = kSrgb ? srgb_decode_table().data() : linear_u8_decode_table();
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

template <RenderOp kOp>
RowsFn pick(PixelFormat f, Transfer tr) {
  const bool srgb = tr == Transfer::Srgb;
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

RowsFn rows(RenderOp op, PixelFormat f, Transfer tr) {
  return op == RenderOp::Apply    ? pick<RenderOp::Apply>(f, tr)
         : op == RenderOp::Remove ? pick<RenderOp::Remove>(f, tr)
                                  : pick<RenderOp::Transfer>(f, tr);
}

}  // namespace

const KernelSet& kernels() {
  static const KernelSet set{AERIAL_KERNEL_ISA_NAME, scan_rows, rows};
  return set;
}
