// The scalar reference kernel (render_plan.hpp): per pixel, Γ from the float table (or, with
// RenderOptions::exact, from Eq. 17 in double), K of the operation, an optional per-pixel airlight
// from the airlight ring, then per lane I' = I·K + (B − A·K) (8-bit: decoded through the 256-entry
// table, re-encoded exactly). It is the path for exact Γ and for the airlight ring, and the
// permanent oracle of the fast kernels (fast_kernels.inc): on the table path they must give the
// same bits on every format, layout and instruction set (tests/cpp/render_kernels_test.cpp).
#pragma once

#include "core/render/render_plan.hpp"

namespace aerial::render {

// isa "reference": rows() handles every format the renderer takes, for every plan.
const KernelSet& reference_kernels();

}  // namespace aerial::render
