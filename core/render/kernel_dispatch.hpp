// Which kernel set renders (render_plan.hpp): the widest instruction set the CPU has among those
// compiled in (fast_kernels_<isa>.cpp: avx512, avx2, baseline), chosen once, or the one the
// environment variable AERIAL_RENDER_ISA names (for benchmarks). Tests force each one in turn, and
// the reference kernel, through set_render_kernels_for_testing.
#pragma once

#include <string>
#include <vector>

#include "core/render/render_plan.hpp"

namespace aerial::render {

// The fast kernels in use (never the reference: a plan the fast kernels do not take, exact Γ or
// an airlight ring, goes to reference_kernels() whatever this is).
const KernelSet& fast_kernels();

// The instruction sets compiled in that this CPU runs, widest first, then "reference".
std::vector<std::string> available_render_isas();

// Every fast instruction set compiled in, widest first, whether or not this CPU runs it (tests
// report the ones they cannot run; AERIAL_REQUIRE_ISAS makes that a failure).
std::vector<std::string> compiled_render_isas();

// Test hook: render every following call with `isa` (one of available_render_isas(); "reference"
// sends the table path to the reference kernel too); "" restores the automatic choice. Not for
// concurrent use with rendering. Throws InvalidArgument for an isa that is not available.
void set_render_kernels_for_testing(const std::string& isa);

}  // namespace aerial::render
