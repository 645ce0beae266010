#include "core/render/kernel_dispatch.hpp"

#include <atomic>
#include <cstdlib>
#include <cstring>

#include "core/common/error.hpp"
#include "core/render/reference_kernel.hpp"

namespace aerial::render {

namespace kernels_baseline {
const KernelSet& kernels();
}
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define AERIAL_X86_KERNELS 1
namespace kernels_avx2 {
const KernelSet& kernels();
}
namespace kernels_avx512 {
const KernelSet& kernels();
}
#else
#define AERIAL_X86_KERNELS 0
#endif

namespace {

// Widest first.
std::vector<const KernelSet*> supported() {
  std::vector<const KernelSet*> v;
#if AERIAL_X86_KERNELS
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") &&
      __builtin_cpu_supports("avx512vbmi"))
    v.push_back(&kernels_avx512::kernels());
  if (__builtin_cpu_supports("avx2")) v.push_back(&kernels_avx2::kernels());
#endif
  v.push_back(&kernels_baseline::kernels());
  return v;
}

// The widest supported set, or the one $AERIAL_RENDER_ISA names (benchmarks compare instruction
// sets with it; a name that is not available here is ignored).
const KernelSet& automatic() {
  static const KernelSet* best = [] {
    const std::vector<const KernelSet*> v = supported();
    if (const char* want = std::getenv("AERIAL_RENDER_ISA"))
      for (const KernelSet* k : v)
        if (std::strcmp(want, k->isa) == 0) return k;
    return v.front();
  }();
  return *best;
}

std::atomic<const KernelSet*> g_forced{nullptr};

}  // namespace

const KernelSet& fast_kernels() {
  const KernelSet* f = g_forced.load(std::memory_order_acquire);
  return f ? *f : automatic();
}

std::vector<std::string> available_render_isas() {
  std::vector<std::string> names;
  for (const KernelSet* k : supported()) names.emplace_back(k->isa);
  names.emplace_back(reference_kernels().isa);
  return names;
}

std::vector<std::string> compiled_render_isas() {
  // the names only: a set's kernels() is compiled for its instruction set, not called here
#if AERIAL_X86_KERNELS
  return {"avx512", "avx2", "baseline"};
#else
  return {"baseline"};
#endif
}

void set_render_kernels_for_testing(const std::string& isa) {
  if (isa.empty()) {
    g_forced.store(nullptr, std::memory_order_release);
    return;
  }
  if (isa == reference_kernels().isa) {
    g_forced.store(&reference_kernels(), std::memory_order_release);
    return;
  }
  for (const KernelSet* k : supported())
    if (isa == k->isa) {
      g_forced.store(k, std::memory_order_release);
      return;
    }
  fail(ErrorKind::InvalidArgument, "isa = '", isa, "': not compiled in or not supported here");
}

}  // namespace aerial::render
