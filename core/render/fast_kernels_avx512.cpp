// The fast kernels compiled for AVX-512 (F, BW, DQ, VL, VBMI; 512-bit vectors preferred), on x86-64
// with GCC or Clang; elsewhere this file is empty and kernel_dispatch.cpp never offers "avx512". No
// FMA (see fast_kernels_avx2.cpp).
#include "core/render/fast_kernels_prelude.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define AERIAL_HAVE_KERNELS_AVX512 1
#if defined(__clang__)
#pragma clang attribute push( \
    __attribute__((target("avx512f,avx512bw,avx512dq,avx512vl,avx512vbmi"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx512f,avx512bw,avx512dq,avx512vl,avx512vbmi,prefer-vector-width=512")
#endif
namespace aerial::render::kernels_avx512 {
#define AERIAL_KERNEL_ISA_NAME "avx512"
#define AERIAL_KERNEL_AVX512 1
#include "core/render/fast_kernels.inc"
#undef AERIAL_KERNEL_ISA_NAME
#undef AERIAL_KERNEL_AVX512
}  // namespace aerial::render::kernels_avx512
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
#endif
