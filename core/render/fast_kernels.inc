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
  float a[3], b[3];
  // A and B of colour lane l of packed 3-lane pixels (r, g, b, r, …; BGR8 memory order): a[l % 3],
  // for the blocks' packed vectors (8 or 16 lanes from lane 8v or 16v).
  alignas(64) float a_packed[48];
  alignas(64) float b_packed[48];
  // Transfer's ratio per lane of 4-lane pixels (r, g, b, ·) in memory-lane order, repeated for
  // vectors of up to 16 lanes; 1 in the · lanes.
  alignas(64) float ratio_lanes[16];
  float floor, inverse_floor;
  // sRGB apply: blocks whose nearest processed pixel's j1 is ≥ this encode no value in the
  // linear segment (Plan::apply_above_linear_bits as a j1); UINT32_MAX if none.
  std::uint32_t linear_free_j1;
};

// Float images: one pixel per step with 4-lane vectors (GCC/Clang vector extensions, any target):
// both knots of a pixel's Γ are one 16-byte load each (r, g, b, 0), instead of six gathers.
typedef float V4f __attribute__((vector_size(16)));
typedef std::uint32_t V4u __attribute__((vector_size(16)));

// A depth's knot (its first float in the table: 4·index) and weight in a table [lo, hi], as pass A
// computes them: the depth bits clamped to the table, the knot from the high bits, the weight from
// the low ones.
[[gnu::always_inline]] inline void knot_of_depth(std::uint32_t s, std::uint32_t lo,
                                                 std::uint32_t hi, std::uint32_t& j, float& f) {
  std::uint32_t c = s > lo ? s : lo;
  c = (c < hi ? c : hi) - lo;
  j = (c >> GammaTable::kShift) * 4;
  f = static_cast<float>(static_cast<int>(c & ((1u << GammaTable::kShift) - 1))) *
      (1.0f / (1u << GammaTable::kShift));
}

// Two passes over a block of ≤ kChunk pixels that stays in L1: (1) per pixel, Γ from the table as
// one 4-lane vector, K and the lane mask stored interleaved like the pixels (16-byte stores at a
// stride of kC floats; the buffers have one pixel of slack); (2) a flat, auto-vectorised loop over
// all lanes: out = on ? B + (in − A)·K : in, with A and B as per-lane patterns.
// Passes A and B, shared by the float and 8-bit blocks (inlined into each SIMD clone).
// Pass A (vectorised): per pixel the process flag and, per table, the knot index and weight.
// Returns how many pixels of the block are processed, so blocks where all are (or none is) skip
// the per-lane keep logic. kNearest: *nearest_j1 = the smallest j1 of a processed pixel (that of
// the nearest one; UINT32_MAX when none is).
template <RenderOp kOp, bool kMask, typename T, bool kNearest = false>
[[gnu::always_inline]] inline int pass_a(const FastParams& q, const std::uint32_t* __restrict d,
                                         const std::uint8_t* __restrict m, const T* __restrict in,
                                         int n, int lanes_per_px, Block& blk,
                                         std::uint32_t* nearest_j1 = nullptr) {
  // The next block's pixels and depths are requested now, while this one computes.
  for (int o = 0; o < lanes_per_px * n; o += 64 / static_cast<int>(sizeof(T)))  // a line each
    __builtin_prefetch(in + lanes_per_px * n + o);
  for (int o = 0; o < n; o += 16) __builtin_prefetch(d + n + o);
  std::uint32_t* __restrict need = blk.need;
  std::uint32_t* __restrict j1 = blk.j1;
  std::uint32_t* __restrict j2 = blk.j2;
  float* __restrict f1 = blk.f1;
  float* __restrict f2 = blk.f2;
  std::uint32_t count = 0, j_min = ~0u;
  for (int i = 0; i < n; ++i) {
    const std::uint32_t s = d[i];
    std::uint32_t on = (s > q.skip_bits) & (s < kInfBits);
    if (kMask) on &= (m[i] != 0);
    count += on;
    need[i] = 0u - on;
    std::uint32_t j;
    float f;
    knot_of_depth(s, q.lo1, q.hi1, j, f);
    j1[i] = j;
    f1[i] = f;
    if (kNearest) {
      const std::uint32_t j_on = j | (on - 1u);  // ~0 where not processed
      j_min = j_on < j_min ? j_on : j_min;
    }
    if (kOp == RenderOp::Transfer) {
      knot_of_depth(s, q.lo2, q.hi2, j, f);
      j2[i] = j;
      f2[i] = f;
    }
  }
  if (kNearest) *nearest_j1 = j_min;
  return static_cast<int>(count);
}

// K from the source's Γ (and, for transfer, the target's Γ2), lane by lane, as every kernel
// computes it: apply Γ; remove 1 / (Γ > floor ? Γ : floor); transfer
// ratio · min(Γ2 / (Γ > FLT_MIN ? Γ : FLT_MIN), 1 / floor). V: a vector of 4, 8 or 16 floats
// (GCC/Clang vector extensions) holding pixels as (r, g, b, ·) in memory-lane order.
template <RenderOp kOp, typename V>
[[gnu::always_inline]] inline V k_of_gamma(const FastParams& q, const V& g, const V& g2) {
  if constexpr (kOp == RenderOp::Apply) {
    return g;
  } else if constexpr (kOp == RenderOp::Remove) {
    const V fl = V{} + q.floor;
    return 1.0f / (g > fl ? g : fl);
  } else {
    const V tiny = V{} + FLT_MIN, inv_floor = V{} + q.inverse_floor;
    V ratio;
    std::memcpy(&ratio, q.ratio_lanes, sizeof ratio);
    const V q21 = g2 / (g > tiny ? g : tiny);
    return ratio * (q21 < inv_floor ? q21 : inv_floor);
  }
}

// Pass B (per pixel, 4 lanes): Γ from the two knots, K and C0 = B − A·K, stored interleaved like
// the pixels (16-byte stores at a stride of kC lanes; the buffers have a pixel of slack).
// B + (I − A)·K = I·K + C0. Unless kAll, lanes left alone get K = the NaN pattern kKeep (never a
// value of K), which pass C turns back into the lane's own bits (alpha is always left alone).
template <RenderOp kOp, int kC, bool kBgr, bool kAll>
[[gnu::always_inline]] inline void pass_b(const FastParams& q, int n, Block& blk) {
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
    V4f g2 = g;
    if (kOp == RenderOp::Transfer) {
      V4f b0, b1;
      std::memcpy(&b0, knots2 + j2[i], 16);
      std::memcpy(&b1, knots2 + j2[i] + 4, 16);
      g2 = b0 + f2[i] * (b1 - b0);
      if (kBgr) g2 = V4f{g2[2], g2[1], g2[0], g2[3]};
    }
    const V4f k = k_of_gamma<kOp>(q, g, g2);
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
// Remove and transfer: returns non-zero when a processed lane's I·K + C0 is not finite (its
// exponent bits all set), for fix_overflow (render_plan.hpp).
template <RenderOp kOp, bool kAll>
[[gnu::always_inline]] inline std::uint32_t pass_c_float(const float* __restrict in,
                                                         float* __restrict out, int lanes,
                                                         const Block& blk) {
  const float* __restrict kb = blk.k;
  const float* __restrict cb = blk.c0;
  std::uint32_t nonfinite = 0;
  for (int j = 0; j < lanes; ++j) {
    const float v = in[j];
    const float kj = kb[j];
    float r = v * kj + cb[j];
    if (kOp != RenderOp::Apply) {
      std::uint32_t rb, kjb;
      std::memcpy(&rb, &r, 4);
      std::memcpy(&kjb, &kj, 4);
      const std::uint32_t processed = kAll ? 1u : static_cast<std::uint32_t>(kjb != kKeepBits);
      nonfinite |= static_cast<std::uint32_t>((rb & kInfBits) == kInfBits) & processed;
      r = r > 0.0f ? r : 0.0f;
    }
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
  return nonfinite;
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
typedef float V16f __attribute__((vector_size(64)));  // AVX-512 blocks only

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

// Copies n bytes to dst, the 64-byte lines it covers whole with streaming stores (16 bytes each),
// the partial lines at its ends with plain ones. Without AERIAL_STREAM_STORES, memcpy.
[[gnu::always_inline]] inline void stream_copy(std::uint8_t* __restrict dst,
                                               const std::uint8_t* __restrict src, std::size_t n) {
#if AERIAL_STREAM_STORES
  std::size_t head = (64 - (reinterpret_cast<std::uintptr_t>(dst) & 63)) & 63;
  head = head < n ? head : n;
  std::memcpy(dst, src, head);
  std::size_t i = head;
  for (; i + 64 <= n; i += 64)
    for (int k = 0; k < 64; k += 16) {
      V4f v;
      std::memcpy(&v, src + i + k, 16);
      __builtin_ia32_movntps(reinterpret_cast<float*>(dst + i + k), v);
    }
  std::memcpy(dst + i, src + i, n - i);
#else
  std::memcpy(dst, src, n);
#endif
}

// Γ of pixels (i, i + 1) as (r, g, b, ·, r, g, b, ·); f2 = (f_i ×4, f_i+1 ×4).
[[gnu::always_inline]] inline void gamma_pair(V8f& g, const float* __restrict knots,
                                              std::uint32_t ju, std::uint32_t jw, const V8f& f2) {
  // A pixel's two knots are adjacent: one 32-byte load each, then two lane shuffles.
  V8f u, w;
  std::memcpy(&u, knots + ju, 32);
  std::memcpy(&w, knots + jw, 32);
  const V8f lo = __builtin_shufflevector(u, w, 0, 1, 2, 3, 8, 9, 10, 11);
  const V8f hi = __builtin_shufflevector(u, w, 4, 5, 6, 7, 12, 13, 14, 15);
  g = lo + f2 * (hi - lo);
}

// Its own (cloned) function, so block_float's other paths keep their code. kBlend: some pixels of
// the block are left alone (blk.need = 0): they get their input bits back through a per-lane
// select, so a block with scattered geometry costs the same as a full one instead of taking the
// K/C0 buffer passes (which would make scattered geometry slower than full geometry).
template <bool kStream, bool kBlend>
void apply_rgb_all(const FastParams& q, const float* __restrict in, float* __restrict out, int n,
                   const Block& blk) {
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
  V8f av[3], bv[3];
  for (int v = 0; v < 3; ++v) load8(av[v], q.a_packed + 8 * v), load8(bv[v], q.b_packed + 8 * v);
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

// Remove and transfer: the block's lanes that overflowed (pass C's flag), redone in double by
// fix_overflow (render_plan.hpp), as the reference kernel does. Outside the vector loops: rare.
[[gnu::noinline]] inline void fix_block_overflow(const FastParams& q, const float* in, float* out,
                                                 int n, int kC, Block& blk) {
  const float* kb = blk.k;
  blk.overflowed += fix_overflow(
      in, out, n, kC, [&](int j) { return kb[j]; }, [&](int j) { return q.a[j % kC]; },
      [&](int j) { return q.b[j % kC]; });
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
    if (pass_c_float<kOp, true>(in, out, kC * n, blk) != 0)
      fix_block_overflow(q, in, out, n, kC, blk);
  } else {
    pass_b<kOp, kC, false, false>(q, n, blk);
    if (pass_c_float<kOp, false>(in, out, kC * n, blk) != 0)
      fix_block_overflow(q, in, out, n, kC, blk);
  }
}

// 8-bit pass C, lane by lane: decode through the 256-entry table, I·K + C0, encode exactly
// (srgb_codec.hpp); lanes whose K is kKeep take their byte back. The baseline kernels' pass C and
// the vector kernels' tail; the vector loops (block_u8_fused, block_u8_avx512) do the same
// operations.
template <bool kSrgb>
[[gnu::always_inline]] inline void pass_c_u8(const std::uint8_t* __restrict in,
                                             std::uint8_t* __restrict out, int lanes,
                                             const Block& blk, const float* __restrict dec,
                                             const SrgbEncodeTable& enc) {
  for (int j = 0; j < lanes; ++j) {
    const std::uint8_t raw = in[j];
    const float kj = blk.k[j];
    const float r = dec[raw] * kj + blk.c0[j];
    const std::uint8_t code = kSrgb ? srgb_encode_fast(enc, r) : linear_encode_u8(r);
    std::uint32_t kjb;
    std::memcpy(&kjb, &kj, 4);
    out[j] = kjb != kKeepBits ? code : raw;
  }
}

#if defined(AERIAL_KERNEL_AVX2) || defined(AERIAL_KERNEL_AVX512)
// The pixels i … n − 1 of an 8-bit block after a vector loop's last full step: their pass A
// results moved to the block's start, then pass_b and pass_c_u8, which compute what the vector
// loops do.
template <RenderOp kOp, int kC, bool kSrgb, bool kBgr>
[[gnu::always_inline]] inline void block_u8_tail(const FastParams& q, const std::uint8_t* in,
                                                 std::uint8_t* out, int i, int n, Block& blk,
                                                 const float* __restrict dec,
                                                 const SrgbEncodeTable& table) {
  const int rest = n - i;
  for (int t = 0; t < rest; ++t) {
    blk.need[t] = blk.need[i + t], blk.j1[t] = blk.j1[i + t], blk.f1[t] = blk.f1[i + t];
    if (kOp == RenderOp::Transfer) blk.j2[t] = blk.j2[i + t], blk.f2[t] = blk.f2[i + t];
  }
  pass_b<kOp, kC, kBgr, false>(q, rest, blk);
  pass_c_u8<kSrgb>(in + kC * i, out + kC * i, kC * rest, blk, dec, table);
}
#endif

#if defined(AERIAL_KERNEL_AVX512)
// The 256-entry decode table as four byte planes (byte k of every entry), for decode48; built
// once per table (decode_planes).
struct DecodePlanes {
  alignas(64) std::uint8_t plane[4][256];
  explicit DecodePlanes(const float* dec) {
    for (int b = 0; b < 256; ++b) {
      std::uint32_t bits;
      std::memcpy(&bits, dec + b, 4);
      for (int k = 0; k < 4; ++k) plane[k][b] = static_cast<std::uint8_t>(bits >> (8 * k));
    }
  }
};

template <bool kSrgb>
const DecodePlanes& decode_planes() {
  static const DecodePlanes planes(kSrgb ? srgb_decode_table().data() : linear_u8_decode_table());
  return planes;
}

// The decode table's byte planes in registers: plane k, entries 64h … 64h + 63 in tab[k][h].
struct DecodeRegs {
  __m512i tab[4][4];
  explicit DecodeRegs(const DecodePlanes& t) {
    for (int k = 0; k < 4; ++k)
      for (int h = 0; h < 4; ++h)
        tab[k][h] = _mm512_load_si512(reinterpret_cast<const void*>(t.plane[k] + 64 * h));
  }
};

// dec[·] of the 48 colour bytes of a 16-pixel step, as three 16-lane vectors in pixel order,
// without a gather and without memory: each byte plane of the table is looked up with two
// 128-entry byte permutes (AVX-512 VBMI) selected by the index's top bit, and the four planes are
// interleaved into floats by byte and word unpacks. Unpacks work within 128-bit lanes (dword
// m = 4L + i of output k comes from byte 16L + 4k + i), so one byte permute first puts each colour
// byte where that sends it to its lane, and drops alpha bytes (decode_spread).
template <int kC>
constexpr std::array<std::uint8_t, 64> decode_spread() {
  std::array<std::uint8_t, 64> a{};
  for (int l = 0; l < 4; ++l)
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < 4; ++i) {
        const int lane = 16 * k + 4 * l + i;  // colour lane 0…63 (48…63 unused)
        a[16 * l + 4 * k + i] =
            static_cast<std::uint8_t>(kC == 4 ? (4 * (lane / 3) + lane % 3) & 63 : lane);
      }
  return a;
}

[[gnu::always_inline]] inline void decode48(const DecodeRegs& t, __m512i spread, __m512i x,
                                            __m512 out[3]) {
  x = _mm512_permutexvar_epi8(spread, x);
  const __mmask64 top = _mm512_movepi8_mask(x);
  __m512i p[4];
  for (int k = 0; k < 4; ++k)
    p[k] = _mm512_mask_blend_epi8(top, _mm512_permutex2var_epi8(t.tab[k][0], x, t.tab[k][1]),
                                  _mm512_permutex2var_epi8(t.tab[k][2], x, t.tab[k][3]));
  const __m512i a = _mm512_unpacklo_epi8(p[0], p[1]), b = _mm512_unpackhi_epi8(p[0], p[1]);
  const __m512i c = _mm512_unpacklo_epi8(p[2], p[3]), d = _mm512_unpackhi_epi8(p[2], p[3]);
  out[0] = _mm512_castsi512_ps(_mm512_unpacklo_epi16(a, c));
  out[1] = _mm512_castsi512_ps(_mm512_unpackhi_epi16(a, c));
  out[2] = _mm512_castsi512_ps(_mm512_unpacklo_epi16(b, d));
}
#endif

#if defined(AERIAL_KERNEL_AVX2) || defined(AERIAL_KERNEL_AVX512)
#define AERIAL_FUSED_U8 1
#endif

#if defined(AERIAL_KERNEL_AVX2)
// The table encode of 8 lanes (srgb_encode_fast): one gather.
[[gnu::always_inline]] inline __m256i srgb_encode8(const std::uint32_t* __restrict enc, __m256 r) {
  const __m256i lo = _mm256_set1_epi32(static_cast<int>(kSrgbEncodeLoBits));
  const __m256i hi = _mm256_set1_epi32(static_cast<int>(kSrgbEncodeHiBits));
  __m256i x = _mm256_castps_si256(_mm256_max_ps(r, _mm256_setzero_ps()));
  x = _mm256_min_epu32(_mm256_max_epu32(x, lo), hi);
  const __m256i idx = _mm256_srli_epi32(_mm256_sub_epi32(x, lo), kSrgbEncodeShift);
  const __m256i e = _mm256_i32gather_epi32(reinterpret_cast<const int*>(enc), idx, 4);
  const __m256i below =
      _mm256_cmpgt_epi32(_mm256_and_si256(e, _mm256_set1_epi32(0xFFFF)),
                         _mm256_and_si256(x, _mm256_set1_epi32((1 << kSrgbEncodeShift) - 1)));
  return _mm256_add_epi32(_mm256_add_epi32(_mm256_srli_epi32(e, 16), _mm256_set1_epi32(1)), below);
}

// The linear transfer's encode of 8 lanes (linear_encode_u8).
[[gnu::always_inline]] inline __m256i linear_encode8(__m256 r) {
  const __m256 v = _mm256_min_ps(_mm256_max_ps(r, _mm256_setzero_ps()), _mm256_set1_ps(1.0f));
  return _mm256_cvttps_epi32(
      _mm256_add_ps(_mm256_mul_ps(v, _mm256_set1_ps(255.0f)), _mm256_set1_ps(0.5f)));
}

// Test hook (KernelSet::encode_u8): this kernel set's 8-bit encode, 8 lanes at a time.
void encode_u8(const float* in, std::uint8_t* out, std::int64_t n, Transfer transfer) {
  const std::uint32_t* enc = srgb_encode_table().entry;
  const bool srgb = transfer == Transfer::Srgb;
  std::int64_t i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m256 r = _mm256_loadu_ps(in + i);
    const __m256i code = srgb ? srgb_encode8(enc, r) : linear_encode8(r);
    alignas(32) std::int32_t c[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(c), code);
    for (int l = 0; l < 8; ++l) out[i + l] = static_cast<std::uint8_t>(c[l]);
  }
  encode_u8_scalar(in + i, out + i, n - i, srgb);
}

// 8 lanes of 8-bit pixels, their bytes as 32-bit lanes: decode (one gather), I·K + C0, encode,
// lanes with on = 0 keep their byte. The operations of pass_c_u8, for lanes whose K and C0 are in
// registers.
template <bool kSrgb>
[[gnu::always_inline]] inline __m256i codes8_u8(__m256i raw, const V8f& k, const V8f& c0,
                                                const V8u& on, const float* __restrict dec,
                                                const std::uint32_t* __restrict enc) {
  const __m256 dv = _mm256_i32gather_ps(dec, raw, 4);
  __m256 kk, cc;
  std::memcpy(&kk, &k, 32);
  std::memcpy(&cc, &c0, 32);
  const __m256 r = _mm256_add_ps(_mm256_mul_ps(dv, kk), cc);
  const __m256i code = kSrgb ? srgb_encode8(enc, r) : linear_encode8(r);
  __m256i onv;
  std::memcpy(&onv, &on, 32);
  return _mm256_blendv_epi8(raw, code, onv);
}

#endif

#if defined(AERIAL_KERNEL_AVX2)
// K of a pair of pixels (r, g, b, ·, r, g, b, ·) in memory-lane order, as pass_b computes it.
template <RenderOp kOp, bool kBgr>
[[gnu::always_inline]] inline void k_pair(V8f& k, const FastParams& q, const Block& blk, int i,
                                          const V8f& f1x2, const V8f& f2x2) {
  V8f g, g2;
  gamma_pair(g, q.knots1, blk.j1[i], blk.j1[i + 1], f1x2);
  if (kBgr) g = __builtin_shufflevector(g, g, 2, 1, 0, 3, 6, 5, 4, 7);
  g2 = g;
  if (kOp == RenderOp::Transfer) {
    gamma_pair(g2, q.knots2, blk.j2[i], blk.j2[i + 1], f2x2);
    if (kBgr) g2 = __builtin_shufflevector(g2, g2, 2, 1, 0, 3, 6, 5, 4, 7);
  }
  k = k_of_gamma<kOp>(q, g, g2);
}
#endif

#if defined(AERIAL_KERNEL_AVX2)
// The low bytes of three vectors of 8 colour lanes (codes8_u8's results, each < 256), packed:
// dwords 0–2 hold those of lanes 0–3, 8–11, 16–19 and dwords 4–6 those of 4–7, 12–15, 20–23.
[[gnu::always_inline]] inline __m256i packed_bytes24(const __m256i res[3]) {
  return _mm256_packus_epi16(_mm256_packus_epi32(res[0], res[1]),
                             _mm256_packus_epi32(res[2], _mm256_setzero_si256()));
}
#endif

#if defined(AERIAL_KERNEL_AVX2)
// 8-bit blocks, passes B and C fused (8 pixels per step, K and C0 never stored): the float path's
// apply_rgb_all for every operation, on the step's 24 colour lanes as three packed vectors (RGBA8's
// alpha bytes set aside and put back). kBlend: some pixels of the block are left alone (blk.need).
// The pixels after the last group of 8 go through pass_b + the scalar pass C, which compute the
// same values.
template <RenderOp kOp, int kC, bool kSrgb, bool kBgr, bool kBlend>
void block_u8_fused(const FastParams& q, const std::uint8_t* __restrict in,
                    std::uint8_t* __restrict out, int n, Block& blk, const float* __restrict dec,
                    const SrgbEncodeTable& table) {
  const std::uint32_t* __restrict enc = table.entry;
  const std::uint32_t* __restrict need = blk.need;
  // Per-lane A and B (memory-lane order) of the packed colour lanes.
  V8f av[3], bv[3];
  for (int v = 0; v < 3; ++v) load8(av[v], q.a_packed + 8 * v), load8(bv[v], q.b_packed + 8 * v);
  const V8u all = {~0u, ~0u, ~0u, ~0u, ~0u, ~0u, ~0u, ~0u};
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    V8f f8, h8 = {};
    load8(f8, blk.f1 + i);
    if (kOp == RenderOp::Transfer) load8(h8, blk.f2 + i);
    V8f k4[4];
    k_pair<kOp, kBgr>(k4[0], q, blk, i, __builtin_shufflevector(f8, f8, 0, 0, 0, 0, 1, 1, 1, 1),
                      __builtin_shufflevector(h8, h8, 0, 0, 0, 0, 1, 1, 1, 1));
    k_pair<kOp, kBgr>(k4[1], q, blk, i + 2, __builtin_shufflevector(f8, f8, 2, 2, 2, 2, 3, 3, 3, 3),
                      __builtin_shufflevector(h8, h8, 2, 2, 2, 2, 3, 3, 3, 3));
    k_pair<kOp, kBgr>(k4[2], q, blk, i + 4, __builtin_shufflevector(f8, f8, 4, 4, 4, 4, 5, 5, 5, 5),
                      __builtin_shufflevector(h8, h8, 4, 4, 4, 4, 5, 5, 5, 5));
    k_pair<kOp, kBgr>(k4[3], q, blk, i + 6, __builtin_shufflevector(f8, f8, 6, 6, 6, 6, 7, 7, 7, 7),
                      __builtin_shufflevector(h8, h8, 6, 6, 6, 6, 7, 7, 7, 7));
    V8u nv = all;
    if (kBlend) std::memcpy(&nv, need + i, 32);
    // K and the lane masks of the 24 colour lanes as three packed vectors (r, g, b, r, …), for
    // 3- and 4-lane pixels alike: RGBA8's alpha bytes are set aside, not decoded and encoded.
    const V8f k[3] = {__builtin_shufflevector(k4[0], k4[1], 0, 1, 2, 4, 5, 6, 8, 9),
                      __builtin_shufflevector(k4[1], k4[2], 2, 4, 5, 6, 8, 9, 10, 12),
                      __builtin_shufflevector(k4[2], k4[3], 5, 6, 8, 9, 10, 12, 13, 14)};
    V8u on[3] = {all, all, all};
    if (kBlend) {
      on[0] = __builtin_shufflevector(nv, nv, 0, 0, 0, 1, 1, 1, 2, 2);
      on[1] = __builtin_shufflevector(nv, nv, 2, 3, 3, 3, 4, 4, 4, 5);
      on[2] = __builtin_shufflevector(nv, nv, 5, 5, 6, 6, 6, 7, 7, 7);
    }
    if (kC == 4) {
      // The 32 bytes of 8 pixels → their 24 colour bytes in order (in-lane byte shuffle: 12 per
      // 128-bit half, then the halves' dwords joined), three codes8_u8, and back: the codes
      // packed to bytes, spread to 4-byte pixels, alpha bytes from the input.
      const __m256i raw = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(in + 4 * i));
      const __m256i drop_alpha =
          _mm256_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1, 0, 1, 2, 4, 5, 6,
                           8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
      const __m256i colour = _mm256_permutevar8x32_epi32(_mm256_shuffle_epi8(raw, drop_alpha),
                                                         _mm256_setr_epi32(0, 1, 2, 4, 5, 6, 3, 7));
      const __m128i lo = _mm256_castsi256_si128(colour), hi = _mm256_extracti128_si256(colour, 1);
      const __m256i lanes[3] = {_mm256_cvtepu8_epi32(lo),
                                _mm256_cvtepu8_epi32(_mm_unpackhi_epi64(lo, lo)),
                                _mm256_cvtepu8_epi32(hi)};
      __m256i res[3];
      for (int v = 0; v < 3; ++v) {
        const V8f c0 = bv[v] - av[v] * k[v];
        res[v] = codes8_u8<kSrgb>(lanes[v], k[v], c0, on[v], dec, enc);
      }
      // Bytes of colour lanes 0–3, 8–11, 16–19 in the low half, 4–7, 12–15, 20–23 in the high
      // one (dwords 0–2, 4–6); pixels 0–3 (colour lanes 0–11) to the low half, 4–7 to the high.
      const __m256i b = packed_bytes24(res);
      const __m256i halves =
          _mm256_permutevar8x32_epi32(b, _mm256_setr_epi32(0, 4, 1, 3, 5, 2, 6, 7));
      const __m256i add_alpha =
          _mm256_setr_epi8(0, 1, 2, -1, 3, 4, 5, -1, 6, 7, 8, -1, 9, 10, 11, -1, 0, 1, 2, -1, 3, 4,
                           5, -1, 6, 7, 8, -1, 9, 10, 11, -1);
      const __m256i alpha = _mm256_set1_epi32(static_cast<int>(0xFF000000u));
      const __m256i px =
          _mm256_or_si256(_mm256_shuffle_epi8(halves, add_alpha), _mm256_and_si256(raw, alpha));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + 4 * i), px);
    } else {
      // 24 bytes in three 8-byte loads, out by one 16-byte and one 8-byte store (colour lanes
      // 0–3, 4–7, … from the packed halves: dwords 0, 4, 1, 5, 2, 6).
      __m256i res[3];
      for (int v = 0; v < 3; ++v) {
        const V8f c0 = bv[v] - av[v] * k[v];
        const __m256i raw = _mm256_cvtepu8_epi32(
            _mm_loadl_epi64(reinterpret_cast<const __m128i*>(in + 3 * i + 8 * v)));
        res[v] = codes8_u8<kSrgb>(raw, k[v], c0, on[v], dec, enc);
      }
      const __m256i b = packed_bytes24(res);
      const __m256i seq = _mm256_permutevar8x32_epi32(b, _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out + 3 * i), _mm256_castsi256_si128(seq));
      _mm_storel_epi64(reinterpret_cast<__m128i*>(out + 3 * i + 16),
                       _mm256_extracti128_si256(seq, 1));
    }
  }
  if (i < n) block_u8_tail<kOp, kC, kSrgb, kBgr>(q, in, out, i, n, blk, dec, table);
}
#endif

#if defined(AERIAL_KERNEL_AVX512)
// The vector sRGB encode's tables (srgb_codec.hpp, SrgbEncodePoly) in registers, 16 entries each:
// every lookup is a single-register permute.
struct SrgbPolyRegs {
  static_assert(kSrgbPolyIntervalsLog2 == 4, "one 16-entry register per coefficient");
  __m512 c0, c1, c2, scale;
  explicit SrgbPolyRegs(const SrgbEncodePoly& t)
      : c0(_mm512_load_ps(t.coef[0])),
        c1(_mm512_load_ps(t.coef[1])),
        c2(_mm512_load_ps(t.coef[2])),
        scale(_mm512_load_ps(t.scale)) {}
};

// The table encode of 16 lanes (srgb_encode_fast): one gather. For lanes the polynomial cannot
// decide.
[[gnu::always_inline]] inline __m512i srgb_encode16_table(const std::uint32_t* __restrict enc,
                                                          __m512 r) {
  const __m512i lo = _mm512_set1_epi32(static_cast<int>(kSrgbEncodeLoBits));
  const __m512i hi = _mm512_set1_epi32(static_cast<int>(kSrgbEncodeHiBits));
  __m512i x = _mm512_castps_si512(_mm512_max_ps(r, _mm512_setzero_ps()));
  x = _mm512_min_epu32(_mm512_max_epu32(x, lo), hi);
  const __m512i idx = _mm512_srli_epi32(_mm512_sub_epi32(x, lo), kSrgbEncodeShift);
  const __m512i e = _mm512_i32gather_epi32(idx, reinterpret_cast<const int*>(enc), 4);
  const __mmask16 up =
      _mm512_cmpge_epu32_mask(_mm512_and_si512(x, _mm512_set1_epi32((1 << kSrgbEncodeShift) - 1)),
                              _mm512_and_si512(e, _mm512_set1_epi32(0xFFFF)));
  const __m512i base = _mm512_srli_epi32(e, 16);
  return _mm512_mask_add_epi32(base, up, base, _mm512_set1_epi32(1));
}

// Linear → 8-bit code of 16 lanes, exactly srgb_encode_fast (so srgb_encode_u8) lane by lane, in
// byte 2 of each lane (bits 16–23; the rest are not zero): Y ≈ 2^16·255·encode(x) from register
// permutes and a quadratic (SrgbEncodePoly), rounded; lanes within kSrgbPolyGuard of a
// half-integer code (srgb_undecided16) need srgb_encode16_resolve. NaN and x ≤ 0 → 0,
// x ≥ 1 → 255 (x is clamped to [0, the float below 1]; 0 and the small floats take the linear
// segment). What is known of r saves clamps (EncodeRange).
enum class EncodeRange {
  Any,
  NonNegative,  // r ≥ 0, not NaN: apply, I·Γ + A·(1 − Γ) with Γ ∈ [0, 1], A ≥ 0
  // and r ≤ 1 up to rounding (apply with A ≤ 1): x ∈ [1, 2) still gives 255 (scale[15] is
  // exponent 0's, and Y ≥ 255·2^16 there)
  UpToOne,
};

// The lanes of srgb_encode16's code words w that it cannot decide: low 16 bits of w < 2G. Its
// test reads only the low 16 bits, so it also takes a vector whose low halves are the smallest of
// several code words' (the blocks test three vectors at once).
[[gnu::always_inline]] inline __mmask16 srgb_undecided16(__m512i w) {
  static_assert((kSrgbPolyGuard & (kSrgbPolyGuard - 1)) == 0, "2G must be a power of two");
  return _mm512_testn_epi32_mask(w, _mm512_set1_epi32(0xFFFF & ~(2 * kSrgbPolyGuard - 1)));
}

// srgb_encode16 in two steps, so that blocks test the linear segment once for several vectors:
// srgb_word16 gives w = Y + 2^15 + G as a float from the polynomial, with the lanes below the
// breakpoint in lin (their w is not yet right); srgb_word16_linear sets those lanes' w from the
// linear segment. The 2^15 + G is folded into the polynomial's offset (one rounding, w < 2^24:
// an error of ≤ 1/2 unit, within what the guard allows for float arithmetic).
struct SrgbWord {
  __m512 w;       // Y + 2^15 + G, lanes in lin excepted
  __m512 x;       // the value encoded (r, clamped)
  __mmask16 lin;  // lanes below kSrgbPolyLinearBelow
};

template <EncodeRange kRange>
[[gnu::always_inline]] inline SrgbWord srgb_word16(const SrgbPolyRegs& t, __m512 r) {
  const __m512 hi = _mm512_castsi512_ps(_mm512_set1_epi32(static_cast<int>(kSrgbEncodeHiBits)));
  __m512 x = r;
  if (kRange == EncodeRange::Any) x = _mm512_max_ps(x, _mm512_setzero_ps());  // NaN → 0
  if (kRange != EncodeRange::UpToOne) x = _mm512_min_ps(x, hi);
  const __m512i bits = _mm512_castps_si512(x);
  // Permutes read the low 4 bits of each index: the biased exponent's low 4, the mantissa's top 4.
  const __m512i je = _mm512_srli_epi32(bits, 23);
  const __m512i jm = _mm512_srli_epi32(bits, 23 - kSrgbPolyIntervalsLog2);
  // m = the mantissa with a zero exponent, (bits & 0x7FFFFF) | 0x3F800000 for x ≥ 2^-126 (below,
  // zero and subnormals, x takes the linear segment), by vgetmantps: it needs no constant
  // registers, which the step is short of (the integer ternary-logic form needs two, which the
  // compiler would rebuild from general registers every step).
  const __m512 m = _mm512_getmant_ps(x, _MM_MANT_NORM_1_2, _MM_MANT_SIGN_zero);
  __m512 p = _mm512_fmadd_ps(_mm512_permutexvar_ps(jm, t.c2), m, _mm512_permutexvar_ps(jm, t.c1));
  p = _mm512_fmadd_ps(p, m, _mm512_permutexvar_ps(jm, t.c0));
  const __m512 w =
      _mm512_fmsub_ps(p, _mm512_permutexvar_ps(je, t.scale), _mm512_set1_ps(kSrgbWordOffset));
  // x < the breakpoint, compared as integers (x ≥ 0 here, so its bits order like its values)
  const __mmask16 lin =
      _mm512_cmplt_epu32_mask(bits, _mm512_castps_si512(_mm512_set1_ps(kSrgbPolyLinearBelow)));
  return SrgbWord{w, x, lin};
}

[[gnu::always_inline]] inline void srgb_word16_linear(SrgbWord& s) {
  s.w = _mm512_mask_mov_ps(s.w, s.lin,
                           _mm512_fmadd_ps(s.x, _mm512_set1_ps(kSrgbPolyLinearScale),
                                           _mm512_set1_ps(kSrgbWordLinearOffset)));
}

// w = round(Y) + 2^15 + G (± the rounding above): code = w >> 16; undecided where the low 16 bits
// are < 2G.
template <EncodeRange kRange>
[[gnu::always_inline]] inline __m512i srgb_encode16(const SrgbPolyRegs& t, __m512 r) {
  SrgbWord s = srgb_word16<kRange>(t, r);
  srgb_word16_linear(s);
  return _mm512_cvtps_epi32(s.w);
}

// The undecided lanes of srgb_encode16 take the table encode.
[[gnu::always_inline]] inline __m512i srgb_encode16_resolve(const std::uint32_t* __restrict enc,
                                                            __m512i w, __m512 r,
                                                            __mmask16 undecided) {
  return _mm512_mask_mov_epi32(w, undecided, _mm512_slli_epi32(srgb_encode16_table(enc, r), 16));
}

// The linear transfer's encode of 16 lanes (linear_encode_u8), in byte 2 like srgb_encode16.
[[gnu::always_inline]] inline __m512i linear_encode16(__m512 r) {
  const __m512 v = _mm512_min_ps(_mm512_max_ps(r, _mm512_setzero_ps()), _mm512_set1_ps(1.0f));
  return _mm512_slli_epi32(_mm512_cvttps_epi32(_mm512_add_ps(
                               _mm512_mul_ps(v, _mm512_set1_ps(255.0f)), _mm512_set1_ps(0.5f))),
                           16);
}

// Test hook (KernelSet::encode_u8): this kernel set's 8-bit encode, 16 lanes at a time.
void encode_u8(const float* in, std::uint8_t* out, std::int64_t n, Transfer transfer) {
  const bool srgb = transfer == Transfer::Srgb;
  const SrgbPolyRegs poly(srgb_encode_poly());
  const std::uint32_t* enc = srgb_encode_table().entry;
  std::int64_t i = 0;
  for (; i + 16 <= n; i += 16) {
    const __m512 r = _mm512_loadu_ps(in + i);
    __m512i w = srgb ? srgb_encode16<EncodeRange::Any>(poly, r) : linear_encode16(r);
    const __mmask16 undecided = srgb ? srgb_undecided16(w) : 0;
    if (undecided) w = srgb_encode16_resolve(enc, w, r, undecided);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i),
                     _mm512_cvtepi32_epi8(_mm512_srli_epi32(w, 16)));
  }
  encode_u8_scalar(in + i, out + i, n - i, srgb);
}

// Γ of pixels p … p + 3 as (r, g, b, ·) ×4 (pixel p in the low 128 bits): a pixel's two knots are
// one 32-byte load, two pixels' pairs one 64-byte vector, and two 128-bit shuffles of two such
// vectors give the four pixels' lower and upper knots. f16 holds the weights of the step's 16
// pixels, of which these are 4t … 4t + 3. The operations of pass_b, lane by lane.
[[gnu::always_inline]] inline __m512 gamma_quad(const float* __restrict knots,
                                                const std::uint32_t* __restrict j, int t,
                                                __m512 f16) {
  const __m512 u01 = _mm512_insertf32x8(_mm512_castps256_ps512(_mm256_loadu_ps(knots + j[0])),
                                        _mm256_loadu_ps(knots + j[1]), 1);
  const __m512 u23 = _mm512_insertf32x8(_mm512_castps256_ps512(_mm256_loadu_ps(knots + j[2])),
                                        _mm256_loadu_ps(knots + j[3]), 1);
  const __m512 lo = _mm512_shuffle_f32x4(u01, u23, _MM_SHUFFLE(2, 0, 2, 0));  // knots j
  const __m512 hi = _mm512_shuffle_f32x4(u01, u23, _MM_SHUFFLE(3, 1, 3, 1));  // knots j + 1
  const __m512 f = _mm512_permutexvar_ps(
      _mm512_add_epi32(
          _mm512_srli_epi32(_mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0),
                            2),
          _mm512_set1_epi32(4 * t)),
      f16);
  return _mm512_add_ps(lo, _mm512_mul_ps(f, _mm512_sub_ps(hi, lo)));
}

// K of pixels p … p + 3 (p = the step's pixel 4t), as pass_b computes it, in memory-lane order
// (kBgr: table channels (r, g, b) → lanes (b, g, r)).
template <RenderOp kOp, bool kBgr>
[[gnu::always_inline]] inline __m512 k_quad(const FastParams& q, const Block& blk, int p, int t,
                                            __m512 f16, __m512 h16) {
  __m512 g = gamma_quad(q.knots1, blk.j1 + p, t, f16);
  if (kBgr) g = _mm512_permute_ps(g, _MM_SHUFFLE(3, 0, 1, 2));
  __m512 g2 = g;
  if (kOp == RenderOp::Transfer) {
    g2 = gamma_quad(q.knots2, blk.j2 + p, t, h16);
    if (kBgr) g2 = _mm512_permute_ps(g2, _MM_SHUFFLE(3, 0, 1, 2));
  }
  V16f gv, g2v;
  std::memcpy(&gv, &g, 64);
  std::memcpy(&g2v, &g2, 64);
  const V16f k = k_of_gamma<kOp>(q, gv, g2v);
  __m512 out;
  std::memcpy(&out, &k, 64);
  return out;
}

// A step's output bytes from its 48 codes (byte 2 of each lane of three vectors): byte 2 of the
// lanes in order by two two-vector byte permutes; RGBA8's alpha bytes from the input; with
// kBlend, the input's bytes where pixels are left alone (blk.need).
template <int kC>
struct U8Bytes {
  static constexpr __mmask64 step = kC == 4 ? ~__mmask64{0} : (__mmask64{1} << 48) - 1;
  __m512i pick01, pick2, spread;
  U8Bytes() {
    // Byte 2 of lanes 0–15 of the first vector and of the second (colour lanes 0–31), then the
    // step's bytes: colour lane j < 32 from those, j ≥ 32 from byte 2 of the third vector's lane
    // j − 32 (RGBA8: the colour lane of byte 4p + c is 3p + c; alpha bytes come later).
    static constexpr std::array<std::array<std::uint8_t, 64>, 2> kPick = [] {
      std::array<std::array<std::uint8_t, 64>, 2> a{};
      for (int k = 0; k < 64; ++k) {
        a[0][k] = static_cast<std::uint8_t>(k < 16   ? 4 * k + 2
                                            : k < 32 ? 64 + 4 * (k - 16) + 2
                                                     : 0);
        const int j = kC == 4 ? (k % 4 == 3 ? 0 : 3 * (k / 4) + k % 4) : k;  // colour lane
        a[1][k] = static_cast<std::uint8_t>(j < 32 ? j : j < 48 ? 64 + 4 * (j - 32) + 2 : 0);
      }
      return a;
    }();
    // Byte l (< 16·kC) of a step's pixels: pixel l / kC's need byte.
    static constexpr std::array<std::uint8_t, 64> kSpread = [] {
      std::array<std::uint8_t, 64> a{};
      for (int l = 0; l < 64; ++l) a[l] = static_cast<std::uint8_t>(l < 16 * kC ? l / kC : 0);
      return a;
    }();
    pick01 = _mm512_loadu_si512(reinterpret_cast<const void*>(kPick[0].data()));
    pick2 = _mm512_loadu_si512(reinterpret_cast<const void*>(kPick[1].data()));
    spread = _mm512_loadu_si512(reinterpret_cast<const void*>(kSpread.data()));
  }
  // The bytes of the step at pixel i (need from blk).
  template <bool kBlend>
  [[gnu::always_inline]] __m512i bytes(const __m512i code[3], __m512i raw, const Block& blk,
                                       int i) const {
    constexpr __mmask64 kAlpha = 0x8888888888888888ull;  // RGBA8's alpha bytes
    __m512i b = _mm512_permutex2var_epi8(_mm512_permutex2var_epi8(code[0], pick01, code[1]), pick2,
                                         code[2]);
    if (kC == 4) b = _mm512_mask_blend_epi8(kAlpha, b, raw);
    if (kBlend) {
      // need (0 or ~0 per pixel) → one byte per pixel → one mask bit per lane.
      const __m128i need8 =
          _mm512_cvtepi32_epi8(_mm512_loadu_si512(reinterpret_cast<const void*>(blk.need + i)));
      const __mmask64 on =
          _mm512_movepi8_mask(_mm512_permutexvar_epi8(spread, _mm512_castsi128_si512(need8)));
      b = _mm512_mask_blend_epi8(on, raw, b);
    }
    return b;
  }
};

// The lanes a kDeferred block_u8_avx512 block left undecided, in the steps s whose bit is set in
// noted (its return value; blk.redo[s]: the lanes l for which one of the step's three vectors'
// lane l is), encoded exactly one by one (srgb_encode_fast, the reference's encode: what
// srgb_encode16_resolve gives) and their bytes stored again. The value to encode is computed
// again from the pixel (its depth d, or pass A's blk.j1 and blk.f1 where d is null) by the
// vector loop's operations in the same order, so it has the same bits: reading the loop's own
// values back from memory instead waits for its recent vector stores (they do not forward to
// narrower loads). kDeferred is sRGB
// apply only: K = Γ.
template <int kC, bool kBlend>
[[gnu::always_inline]] inline void u8_finish_steps_inline(
    const FastParams& q, const std::uint8_t* __restrict in, const std::uint32_t* __restrict d,
    std::uint8_t* __restrict out, unsigned noted, const Block& blk, const float* __restrict dec,
    const SrgbEncodeTable& table) {
  for (; noted != 0; noted &= noted - 1) {
    const int s = __builtin_ctz(noted);
    for (unsigned lanes = blk.redo[s]; lanes != 0; lanes &= lanes - 1) {
      const int l = __builtin_ctz(lanes);
      for (int v = 0; v < 3; ++v) {
        const int j = 16 * v + l, p = 16 * s + j / 3, c = j % 3;  // colour lane, pixel, lane
        if (kBlend && blk.need[p] == 0) continue;
        std::uint32_t jp;
        float f;
        if (d != nullptr)
          knot_of_depth(d[p], q.lo1, q.hi1, jp, f);  // what pass_a_step gave
        else
          jp = blk.j1[p], f = blk.f1[p];
        const float* knot = q.knots1 + jp + q.tc[c];
        const float k = knot[0] + f * (knot[4] - knot[0]);
        const float c0 = q.b[c] - q.a[c] * k;
        out[kC * p + c] = srgb_encode_fast(table, dec[in[kC * p + c]] * k + c0);
      }
    }
  }
}

template <int kC, bool kBlend>
[[gnu::noinline]] void u8_finish_steps(const FastParams& q, const std::uint8_t* __restrict in,
                                       std::uint8_t* __restrict out, unsigned noted,
                                       const Block& blk, const float* __restrict dec,
                                       const SrgbEncodeTable& table) {
  u8_finish_steps_inline<kC, kBlend>(q, in, nullptr, out, noted, blk, dec, table);
}

// Pass A's knot indices (j1, stored to j) and weights (returned) of 16 pixels from their depth
// bits, as pass_a computes them (apply: the first table only), in the rows the scan marked
// (Plan::row_fast): there every depth is ≥ Plan::apply_above_linear_bits, a knot's depth, so ≥
// lo1, and pass_a's clamp from below changes nothing and is left out.
[[gnu::always_inline]] inline __m512 pass_a_step(const FastParams& q,
                                                 const std::uint32_t* __restrict d,
                                                 std::uint32_t* __restrict j) {
  const __m512i lo = _mm512_set1_epi32(static_cast<int>(q.lo1));
  const __m512i hi = _mm512_set1_epi32(static_cast<int>(q.hi1));
  const __m512i c = _mm512_sub_epi32(
      _mm512_min_epu32(_mm512_loadu_si512(reinterpret_cast<const void*>(d)), hi), lo);
  _mm512_store_si512(reinterpret_cast<void*>(j),
                     _mm512_slli_epi32(_mm512_srli_epi32(c, GammaTable::kShift), 2));
  return _mm512_mul_ps(
      _mm512_cvtepi32_ps(_mm512_and_si512(c, _mm512_set1_epi32((1 << GammaTable::kShift) - 1))),
      _mm512_set1_ps(1.0f / (1u << GammaTable::kShift)));
}

// 8-bit blocks (RGB8, BGR8, RGBA8), passes B and C fused, 16 pixels per step: their 48 colour
// lanes as three 16-lane vectors, decoded in registers (decode48; RGBA8's alpha bytes dropped by
// the same permute), no gather: K of four pixels (r, g, b, ·) to a vector (k_quad), packed like
// the colour lanes by one two-vector permute per output vector; I·K + C0; srgb_encode16; the 48
// codes gathered into the pixels' bytes by two byte permutes (RGBA8: alpha bytes from the input),
// blended with the input's bytes where pixels are left alone (kBlend), and stored at once. The last
// < 16 pixels go through pass_b + pass_c_u8.
// kDeferred (sRGB apply on blocks where no value to encode falls in the linear segment,
// block_u8_pick): no test of the linear segment, and the lanes the polynomial leaves undecided
// are not resolved in the loop: a step with any (≈ 1 % of steps; a branch that is rarely taken, so
// rarely mispredicted) notes them in blk.redo and its bit in the return value, and
// u8_finish_steps encodes them exactly after the loop. (Resolving them in the loop would put a
// test and a branch in every step, and so would the linear segment's test; a note written in
// every step would be a store every step, where the rare branch costs almost nothing.)
template <RenderOp kOp, int kC, bool kSrgb, bool kBgr, bool kBlend, EncodeRange kRange,
          bool kDeferred = false, bool kPassA = false>
[[gnu::noinline]] unsigned block_u8_avx512(const FastParams& q, const std::uint8_t* __restrict in,
                                           std::uint8_t* __restrict out, int n, Block& blk,
                                           const float* __restrict dec,
                                           const SrgbEncodeTable& table,
                                           const std::uint32_t* __restrict d = nullptr) {
  unsigned noted = 0;  // kDeferred: bit s set where blk.redo[s] ≠ 0 (kPassA: reset per chunk)
  static_assert(!kDeferred || (kSrgb && kOp == RenderOp::Apply), "deferred: sRGB apply only");
  static_assert(!kPassA || (kDeferred && !kBlend),
                "pass A in the loop: the rows block_u8 takes row_fast");
  // kPassA: each step's knot indices and weights come from its depths (d) one step ahead, through
  // a two-step buffer, so that its knot loads read indices stored a step earlier.
  alignas(64) std::uint32_t jb[2][16];
  __m512 f_next = _mm512_setzero_ps();
  if (kPassA && n >= 16) f_next = pass_a_step(q, d, jb[0]);
  const SrgbPolyRegs poly(srgb_encode_poly());
  const DecodeRegs planes(decode_planes<kSrgb>());
  const std::uint32_t* __restrict enc = table.entry;
  // K of pixel quads comes in table-channel order (r, g, b, ·), except for BGR transfer, whose
  // per-lane ratio k_quad applies in memory-lane order. Lane l of packed vector v holds colour
  // lane 16v + l = pixel p, memory lane c, i.e. table channel t = c (BGR apply and remove: 2 − c):
  // lane 4p + t of the four (r, g, b, ·) vectors, lane 4p + t − 16v of the two vectors v, v + 1.
  // So BGR apply and remove cost no shuffle.
  constexpr bool kSwap = kBgr && kOp == RenderOp::Transfer;
  constexpr bool kSwapInPack = kBgr && !kSwap;  // BGR8 apply and remove
  static constexpr std::array<std::array<std::int32_t, 16>, 3> kPack = [] {
    std::array<std::array<std::int32_t, 16>, 3> a{};
    for (int v = 0; v < 3; ++v)
      for (int l = 0; l < 16; ++l) {
        const int p = (16 * v + l) / 3, c = (16 * v + l) % 3;
        a[v][l] = 4 * p + (kSwapInPack ? 2 - c : c) - 16 * v;
      }
    return a;
  }();
  static constexpr std::array<std::uint8_t, 64> kDecodeSpread = decode_spread<kC>();
  const __m512i dspread = _mm512_loadu_si512(reinterpret_cast<const void*>(kDecodeSpread.data()));
  __m512i pack[3];
  __m512 av[3], bv[3];
  for (int v = 0; v < 3; ++v) {
    pack[v] = _mm512_loadu_si512(reinterpret_cast<const void*>(kPack[v].data()));
    av[v] = _mm512_load_ps(q.a_packed + 16 * v);
    bv[v] = _mm512_load_ps(q.b_packed + 16 * v);
  }
  const U8Bytes<kC> bytes_of;
  constexpr __mmask64 k48 = (__mmask64{1} << 48) - 1;
  // One step: pixels i … i + 15.
  auto step = [&](int i) __attribute__((always_inline)) {
    // K of pixels 4t … 4t + 3, (r, g, b, ·) each
    __m512 quad[4];
    if constexpr (kPassA) {
      const __m512 f = f_next;
      const std::uint32_t* j = jb[(i / 16) & 1];
      for (int t = 0; t < 4; ++t) quad[t] = gamma_quad(q.knots1, j + 4 * t, t, f);
      if (i + 32 <= n) f_next = pass_a_step(q, d + i + 16, jb[((i / 16) + 1) & 1]);
      __builtin_prefetch(d + i + kChunk);  // the next chunk's (pass_a prefetches per block)
      __builtin_prefetch(in + kC * (i + kChunk));
    } else {
      const __m512 f16 = _mm512_loadu_ps(blk.f1 + i);
      const __m512 h16 = kOp == RenderOp::Transfer ? _mm512_loadu_ps(blk.f2 + i) : f16;
      for (int t = 0; t < 4; ++t) quad[t] = k_quad<kOp, kSwap>(q, blk, i + 4 * t, t, f16, h16);
    }
    // The step's 16·kC bytes: a full load (RGB: while the block has 16 more bytes, else masked).
    const __m512i raw = kC == 4 || i + 32 <= n
                            ? _mm512_loadu_si512(reinterpret_cast<const void*>(in + kC * i))
                            : _mm512_maskz_loadu_epi8(k48, in + kC * i);
    __m512 decoded[3];
    decode48(planes, dspread, raw, decoded);
    __m512i code[3];  // byte 2 of each lane
    SrgbWord word[3];
    __m512 r[3];
    for (int v = 0; v < 3; ++v) {
      const __m512 k = _mm512_permutex2var_ps(quad[v], pack[v], quad[v + 1]);
      const __m512 c0 = _mm512_sub_ps(bv[v], _mm512_mul_ps(av[v], k));
      r[v] = _mm512_add_ps(_mm512_mul_ps(decoded[v], k), c0);
      if (kSrgb)
        word[v] = srgb_word16<kRange>(poly, r[v]);
      else
        code[v] = linear_encode16(r[v]);
    }
    if (kSrgb) {
      // The linear segment (x < 0.0031308): apply and transfer test once for the step (their
      // outputs are rarely that dark); remove, whose outputs often clamp to 0, always takes it.
      if (!kDeferred && (kOp == RenderOp::Remove ||
                         __builtin_expect((word[0].lin | word[1].lin | word[2].lin) != 0, 0)))
        for (int v = 0; v < 3; ++v) srgb_word16_linear(word[v]);
      for (int v = 0; v < 3; ++v) code[v] = _mm512_cvtps_epi32(word[v].w);
      // Lanes the polynomial left undecided (low 16 bits of the code word < 2G, ≈ 2e-4 of
      // lanes): one test for the step, on the smallest low half of the three vectors' lanes, then,
      // rarely, each vector's (one test per step instead of a test and a branch per vector).
      const __m512i low = _mm512_min_epu16(_mm512_min_epu16(code[0], code[1]), code[2]);
      if (kDeferred) {
        // Through a general register: a store from a mask register (kmovw) does not forward to
        // the finish's loads, which then wait for it to reach the cache.
        unsigned undecided = _cvtmask16_u32(srgb_undecided16(low));
        __asm__("" : "+r"(undecided));
        if (__builtin_expect(undecided != 0, 0)) {
          blk.redo[(i % kChunk) / 16] = static_cast<std::uint16_t>(undecided);
          noted |= 1u << ((i % kChunk) / 16);
        }
      } else if (__builtin_expect(srgb_undecided16(low) != 0, 0))
        for (int v = 0; v < 3; ++v) {
          const __mmask16 undecided = srgb_undecided16(code[v]);
          if (undecided != 0) code[v] = srgb_encode16_resolve(enc, code[v], r[v], undecided);
        }
    }
    const __m512i bytes = bytes_of.template bytes<kBlend>(code, raw, blk, i);
    // RGB: 64-byte stores whose last 16 bytes the next step overwrites; the block's last step
    // stores its 48 bytes only (masked stores are slower on some CPUs).
    if (kC == 4 || i + 32 <= n)
      _mm512_storeu_si512(reinterpret_cast<void*>(out + kC * i), bytes);
    else
      _mm512_mask_storeu_epi8(out + kC * i, k48, bytes);
  };
  int i = 0;
  if constexpr (kPassA) {
    // kPassA takes whole rows: the notes of each chunk of kChunk pixels are finished before the
    // next chunk's overwrite them (a loop per chunk, so that no step tests for the chunk's
    // end).
    const int n16 = n & ~15;
    for (int c = 0; c < n16; c += kChunk) {
      const int e = std::min(c + kChunk, n16);
      for (i = c; i < e; i += 16) step(i);
      if (noted != 0)
        u8_finish_steps_inline<kC, false>(q, in + kC * c, d + c, out + kC * c, noted, blk, dec,
                                          table);
      noted = 0;
    }
    i = n16;
  } else {
    for (; i + 16 <= n; i += 16) step(i);
  }
  // (kDeferred: block_u8_deferred, after the steps are finished: the tail moves blk's pass A
  // results, blk.need included.)
  if (!kDeferred && i < n) block_u8_tail<kOp, kC, kSrgb, kBgr>(q, in, out, i, n, blk, dec, table);
  return noted;
}

// block_u8_avx512, kDeferred, then the steps it left.
template <RenderOp kOp, int kC, bool kSrgb, bool kBgr, bool kBlend, EncodeRange kRange>
void block_u8_deferred(const FastParams& q, const std::uint8_t* __restrict in,
                       std::uint8_t* __restrict out, int n, Block& blk, const float* __restrict dec,
                       const SrgbEncodeTable& table) {
  const unsigned noted =
      block_u8_avx512<kOp, kC, kSrgb, kBgr, kBlend, kRange, true>(q, in, out, n, blk, dec, table);
  if (noted != 0) u8_finish_steps<kC, kBlend>(q, in, out, noted, blk, dec, table);
  const int i = n & ~15;  // the vector loop's end
  if (i < n) block_u8_tail<kOp, kC, kSrgb, kBgr>(q, in, out, i, n, blk, dec, table);
}
#endif

#if defined(AERIAL_KERNEL_AVX512)
// A ≤ 1 in every channel: apply's values are ≤ 1 up to rounding (EncodeRange::UpToOne).
[[gnu::always_inline]] inline bool airlight_up_to_one(const FastParams& q) {
  return q.a[0] <= 1.0f && q.a[1] <= 1.0f && q.a[2] <= 1.0f;
}

// block_u8_avx512 with what is known of the block: whether every pixel is processed, the range
// of the values to encode and, for sRGB apply, whether any can fall in the linear segment
// (FastParams::linear_free_j1).
template <RenderOp kOp, int kC, bool kSrgb, bool kBgr>
void block_u8_pick(const FastParams& q, const std::uint8_t* __restrict in,
                   std::uint8_t* __restrict out, int n, int count, std::uint32_t nearest_j1,
                   Block& blk, const float* __restrict dec, const SrgbEncodeTable& enc) {
  constexpr EncodeRange kR = kOp == RenderOp::Apply ? EncodeRange::NonNegative : EncodeRange::Any;
  const bool up_to_one = kOp == RenderOp::Apply && airlight_up_to_one(q);
  if constexpr (kOp == RenderOp::Apply && kSrgb) {
    if (nearest_j1 != ~0u && nearest_j1 >= q.linear_free_j1) {
      constexpr EncodeRange kU = EncodeRange::UpToOne;
      if (count == n) {
        if (up_to_one)
          block_u8_deferred<kOp, kC, kSrgb, kBgr, false, kU>(q, in, out, n, blk, dec, enc);
        else
          block_u8_deferred<kOp, kC, kSrgb, kBgr, false, kR>(q, in, out, n, blk, dec, enc);
      } else {
        if (up_to_one)
          block_u8_deferred<kOp, kC, kSrgb, kBgr, true, kU>(q, in, out, n, blk, dec, enc);
        else
          block_u8_deferred<kOp, kC, kSrgb, kBgr, true, kR>(q, in, out, n, blk, dec, enc);
      }
      return;
    }
  }
  if (count == n) {
    if (up_to_one)
      block_u8_avx512<kOp, kC, kSrgb, kBgr, false, EncodeRange::UpToOne>(q, in, out, n, blk, dec,
                                                                         enc);
    else
      block_u8_avx512<kOp, kC, kSrgb, kBgr, false, kR>(q, in, out, n, blk, dec, enc);
  } else {
    if (up_to_one)
      block_u8_avx512<kOp, kC, kSrgb, kBgr, true, EncodeRange::UpToOne>(q, in, out, n, blk, dec,
                                                                        enc);
    else
      block_u8_avx512<kOp, kC, kSrgb, kBgr, true, kR>(q, in, out, n, blk, dec, enc);
  }
}
#endif

// 8-bit: pass C decodes each lane through the 256-entry table, applies I·K + C0 and re-encodes
// exactly (srgb_codec.hpp); kept lanes take their byte back.
// row_fast (AVX-512 sRGB apply): every pixel of the block is processed and none is nearer than
// Plan::apply_above_linear_bits (the scan's Plan::row_fast): no pass A over the block; its
// groups of 16 pixels take block_u8_avx512 with pass A in the loop, the rest this function.
template <RenderOp kOp, int kC, bool kSrgb, bool kBgr, bool kMask>
void block_u8(const FastParams& q, const std::uint32_t* __restrict d,
              const std::uint8_t* __restrict m, const std::uint8_t* __restrict in,
              std::uint8_t* __restrict out, int n, Block& blk, const float* __restrict dec,
              const SrgbEncodeTable& enc, bool row_fast = false) {
#if defined(AERIAL_KERNEL_AVX512)
  if constexpr (kOp == RenderOp::Apply && kSrgb) {
    if (row_fast) {
      const int n16 = n & ~15;
      if (n16 > 0) {
        // (kPassA finishes its chunks' noted steps itself: nothing comes back to finish.)
        if (airlight_up_to_one(q))
          block_u8_avx512<kOp, kC, kSrgb, kBgr, false, EncodeRange::UpToOne, true, true>(
              q, in, out, n16, blk, dec, enc, d);
        else
          block_u8_avx512<kOp, kC, kSrgb, kBgr, false, EncodeRange::NonNegative, true, true>(
              q, in, out, n16, blk, dec, enc, d);
      }
      if (n16 < n)
        block_u8<kOp, kC, kSrgb, kBgr, kMask>(q, d + n16, kMask ? m + n16 : nullptr, in + kC * n16,
                                              out + kC * n16, n - n16, blk, dec, enc);
      return;
    }
  }
#endif
#if defined(AERIAL_KERNEL_AVX512)
  constexpr bool kNearest = kOp == RenderOp::Apply && kSrgb;
#else
  constexpr bool kNearest = false;
#endif
  std::uint32_t nearest_j1 = ~0u;
  const int count =
      pass_a<kOp, kMask, std::uint8_t, kNearest>(q, d, m, in, n, kC, blk, &nearest_j1);
  const int lanes = kC * n;
  if (count == 0) {
    std::memcpy(out, in, lanes);
    return;
  }
#if defined(AERIAL_FUSED_U8)
#if defined(AERIAL_KERNEL_AVX512)
  block_u8_pick<kOp, kC, kSrgb, kBgr>(q, in, out, n, count, nearest_j1, blk, dec, enc);
#else
  if (count == n)
    block_u8_fused<kOp, kC, kSrgb, kBgr, false>(q, in, out, n, blk, dec, enc);
  else
    block_u8_fused<kOp, kC, kSrgb, kBgr, true>(q, in, out, n, blk, dec, enc);
#endif
#else
  pass_b<kOp, kC, kBgr, false>(q, n, blk);
  pass_c_u8<kSrgb>(in, out, lanes, blk, dec, enc);
#endif
}

template <RenderOp kOp, int kC, bool kFloat, bool kSrgb>
void fused_rows(const Plan& p, int y_begin, int y_end, Block& blk) {
  const std::int64_t px_bytes = kFloat ? 4 * kC : kC;
  const float* dec = kSrgb ? srgb_decode_table().data() : linear_u8_decode_table();
  const SrgbEncodeTable& enc = srgb_encode_table();
  FastParams q;
  q.knots1 = p.from->table.knots();
  q.lo1 = p.from->table.lo_bits();
  q.hi1 = p.from->table.hi_bits();
  const GammaTable& t2 = kOp == RenderOp::Transfer ? p.to->table : p.from->table;
  q.knots2 = t2.knots();
  q.lo2 = t2.lo_bits();
  q.hi2 = t2.hi_bits();
  q.skip_bits = float_bits(p.skip_m);
  float ratio[3];
  for (int c = 0; c < 3; ++c) {  // lane l holds channel c where p.lane[c] == l
    const int l = p.lane[c];
    q.tc[l] = c;
    q.a[l] = p.airlight[c];
    q.b[l] = kOp == RenderOp::Transfer ? p.target[c] : p.airlight[c];
    ratio[l] = p.ratio[c];
  }
  for (int l = 0; l < 16; ++l) q.ratio_lanes[l] = l % 4 == 3 ? 1.0f : ratio[l % 4];
  for (int l = 0; l < 48; ++l) q.a_packed[l] = q.a[l % 3], q.b_packed[l] = q.b[l % 3];
  q.floor = p.gamma_floor;
  q.inverse_floor = p.inverse_floor;
  q.linear_free_j1 = ~0u;
  if (p.apply_above_linear_bits != ~0u) {  // as a j1: the knot pass A gives that depth
    float unused;
    knot_of_depth(p.apply_above_linear_bits, q.lo1, q.hi1, q.linear_free_j1, unused);
  }
  const int w = p.src->width;
  // In place, each block is first copied to L1 so the kernel's in and out never alias.
  unsigned char* scratch = reinterpret_cast<unsigned char*>(blk.scratch);
  constexpr int kScratchPx = kChunk;
  // Large out-of-place outputs are written with streaming stores (no read-for-ownership of lines
  // that are only overwritten): float blocks store them directly, 8-bit blocks render into L1
  // scratch first (their vector stores overlap and are unaligned) and stream it out. Except 8-bit
  // apply, the cheapest 8-bit kernel and still compute-bound, for which that extra pass over the
  // block costs more than the reads it saves (remove and transfer keep streaming: dropping it gains
  // them nothing).
  const bool stream = AERIAL_STREAM_STORES && !p.in_place && (kFloat || kOp != RenderOp::Apply) &&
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
    const bool row_fast = y < p.row_fast_count && p.row_fast[y] != 0;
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
#if defined(AERIAL_KERNEL_AVX512)
        if (kOp == RenderOp::Apply && kSrgb && row_fast && !stream) {  // the row's span at once
          // (every pixel of a marked row is processed: no mask to read)
          if (kC == 3 && p.lane[0] == 2)
            block_u8<kOp, kC, kSrgb, true, false>(q, d + x, nullptr, bin, bout, n, blk, dec, enc,
                                                  true);
          else
            block_u8<kOp, kC, kSrgb, false, false>(q, d + x, nullptr, bin, bout, n, blk, dec, enc,
                                                   true);
          x += n;
          continue;
        }
#endif
        for (int b0 = 0; b0 < n; b0 += kChunk) {
          const int bn = std::min(kChunk, n - b0);
          const std::uint8_t* mi = m ? m + x + b0 : nullptr;
          const std::uint8_t* i8 = bin + kC * b0;
          std::uint8_t* const dst8 = bout + kC * b0;
          std::uint8_t* o8 = stream ? reinterpret_cast<std::uint8_t*>(blk.scratch) : dst8;
          if (kC == 3 && p.lane[0] == 2) {  // BGR8
            if (m)
              block_u8<kOp, kC, kSrgb, true, true>(q, d + x + b0, mi, i8, o8, bn, blk, dec, enc,
                                                   row_fast);
            else
              block_u8<kOp, kC, kSrgb, true, false>(q, d + x + b0, mi, i8, o8, bn, blk, dec, enc,
                                                    row_fast);
          } else {
            if (m)
              block_u8<kOp, kC, kSrgb, false, true>(q, d + x + b0, mi, i8, o8, bn, blk, dec, enc,
                                                    row_fast);
            else
              block_u8<kOp, kC, kSrgb, false, false>(q, d + x + b0, mi, i8, o8, bn, blk, dec, enc,
                                                     row_fast);
          }
          if (stream) stream_copy(dst8, o8, static_cast<std::size_t>(kC) * bn);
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

#if !defined(AERIAL_KERNEL_AVX2) && !defined(AERIAL_KERNEL_AVX512)
// Test hook (KernelSet::encode_u8): the baseline kernels' encode, pass_c_u8's.
void encode_u8(const float* in, std::uint8_t* out, std::int64_t n, Transfer transfer) {
  encode_u8_scalar(in, out, n, transfer == Transfer::Srgb);
}
#endif

}  // namespace

const KernelSet& kernels() {
  static const KernelSet set{AERIAL_KERNEL_ISA_NAME, scan_rows, rows, encode_u8};
  return set;
}
