// The fast kernels compiled for AVX2 (x86-64 with GCC or Clang; elsewhere this file is empty and
// kernel_dispatch.cpp never offers "avx2"). FMA stays off, as in the reference kernel: a fused
// multiply-add rounds once where the reference rounds twice, so it would change bits.
#include "core/render/fast_kernels_prelude.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define AERIAL_HAVE_KERNELS_AVX2 1
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif
namespace aerial::render::kernels_avx2 {
#define AERIAL_KERNEL_ISA_NAME "avx2"
#define AERIAL_KERNEL_AVX2 1
#include "core/render/fast_kernels.inc"
#undef AERIAL_KERNEL_ISA_NAME
#undef AERIAL_KERNEL_AVX2
}  // namespace aerial::render::kernels_avx2
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
#endif
