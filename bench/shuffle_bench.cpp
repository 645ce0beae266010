// Throughput of single AVX-512 instructions on this CPU (bench/RESULTS.md): twelve
// independent chains of one instruction, so that issue width, not latency, sets the time. The
// counter ns_per_op is the time per instruction; vaddps issues 2 per cycle on the CPUs this was
// written for, so 1 / (2 · its ns_per_op) is the clock in GHz, and the others' ns_per_op against
// vaddps's is their issue rate against 2 per cycle. Guides the 8-bit render kernels' choice of
// shuffles (core/render/fast_kernels.inc): in-lane unpacks and shuffles against cross-lane
// permutes. Skipped on CPUs without AVX-512 (F and BW).
#include <benchmark/benchmark.h>
#include <immintrin.h>

namespace {

enum Op { kUnpackLoPs, kUnpackLoPd, kShufPs, kPermPs, kShufF32x4, kAddPs, kPermT2Ps, kUnpackLoBw };
constexpr const char* kNames[] = {"vunpcklps",  "vunpcklpd", "vshufps",   "vpermps",
                                  "vshuff32x4", "vaddps",    "vpermt2ps", "vpunpcklbw"};

template <Op kOp>
__attribute__((target("avx512f,avx512bw"), always_inline)) inline __m512 op(__m512 a, __m512 b) {
  if constexpr (kOp == kUnpackLoPs) return _mm512_unpacklo_ps(a, b);
  if constexpr (kOp == kUnpackLoPd)
    return _mm512_castpd_ps(_mm512_unpacklo_pd(_mm512_castps_pd(a), _mm512_castps_pd(b)));
  if constexpr (kOp == kShufPs) return _mm512_shuffle_ps(a, b, 0x44);
  if constexpr (kOp == kPermPs) return _mm512_permutexvar_ps(_mm512_castps_si512(b), a);
  if constexpr (kOp == kShufF32x4) return _mm512_shuffle_f32x4(a, b, 0x88);
  if constexpr (kOp == kAddPs) return _mm512_add_ps(a, b);
  if constexpr (kOp == kPermT2Ps) return _mm512_permutex2var_ps(a, _mm512_castps_si512(b), b);
  return _mm512_castsi512_ps(_mm512_unpacklo_epi8(_mm512_castps_si512(a), _mm512_castps_si512(b)));
}

constexpr long kIterations = 1 << 20;  // × 12 instructions per timed loop

template <Op kOp>
__attribute__((target("avx512f,avx512bw"), noinline)) float chains() {
  // Twelve named registers (an array would be kept in memory).
  __m512 x0 = _mm512_set1_ps(1.0f), x1 = x0, x2 = x0, x3 = x0, x4 = x0, x5 = x0, x6 = x0, x7 = x0,
         x8 = x0, x9 = x0, x10 = x0, x11 = x0;
  const __m512 y = _mm512_set1_ps(1e-30f);  // no overflow, no subnormals in 2^20 adds
  for (long it = 0; it < kIterations; ++it) {
    x0 = op<kOp>(x0, y), x1 = op<kOp>(x1, y), x2 = op<kOp>(x2, y), x3 = op<kOp>(x3, y);
    x4 = op<kOp>(x4, y), x5 = op<kOp>(x5, y), x6 = op<kOp>(x6, y), x7 = op<kOp>(x7, y);
    x8 = op<kOp>(x8, y), x9 = op<kOp>(x9, y), x10 = op<kOp>(x10, y), x11 = op<kOp>(x11, y);
    // Keeps the twelve chains apart and in registers (no folding across iterations).
    __asm__ volatile("" : "+v"(x0), "+v"(x1), "+v"(x2), "+v"(x3), "+v"(x4), "+v"(x5));
    __asm__ volatile("" : "+v"(x6), "+v"(x7), "+v"(x8), "+v"(x9), "+v"(x10), "+v"(x11));
  }
  const __m512 s =
      _mm512_add_ps(_mm512_add_ps(_mm512_add_ps(_mm512_add_ps(x0, x1), _mm512_add_ps(x2, x3)),
                                  _mm512_add_ps(_mm512_add_ps(x4, x5), _mm512_add_ps(x6, x7))),
                    _mm512_add_ps(_mm512_add_ps(x8, x9), _mm512_add_ps(x10, x11)));
  return _mm512_reduce_add_ps(s);
}

template <Op kOp>
void BM_Shuffle(benchmark::State& state) {
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("avx512bw")) {
    state.SkipWithError("this CPU has no AVX-512 (F and BW)");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(chains<kOp>());
  state.SetLabel(kNames[kOp]);
  state.counters["ns_per_op"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * kIterations * 12,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

BENCHMARK(BM_Shuffle<kAddPs>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Shuffle<kUnpackLoPs>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Shuffle<kUnpackLoPd>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Shuffle<kShufPs>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Shuffle<kUnpackLoBw>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Shuffle<kPermPs>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Shuffle<kShufF32x4>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Shuffle<kPermT2Ps>)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
