// The fast kernels for the compiler's baseline instruction set (x86-64: SSE2; any target).
#include "core/render/fast_kernels_prelude.hpp"

namespace aerial::render::kernels_baseline {
#define AERIAL_KERNEL_ISA_NAME "baseline"
#include "core/render/fast_kernels.inc"
#undef AERIAL_KERNEL_ISA_NAME
}  // namespace aerial::render::kernels_baseline
