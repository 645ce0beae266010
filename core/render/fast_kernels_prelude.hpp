// Everything fast_kernels.inc uses, included by each fast_kernels_<isa>.cpp before it switches the
// instruction set: header functions keep the baseline target (and may be inlined into the wider
// kernels), only the kernels themselves are compiled for the wider one.
#pragma once

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#if defined(__x86_64__)
// GCC 12 reports "'__Y' may be used uninitialized" hundreds of times from inside its own AVX-512
// headers (the _mm512_undefined_* operands of unmasked intrinsics; GCC bug 105593, fixed in 13):
// nothing in the kernels. The warning is placed at the header's lines, so it is turned off for
// the header alone.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ < 13
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#else
#include <immintrin.h>
#endif
#endif

#include "core/common/srgb.hpp"
#include "core/render/gamma_table.hpp"
#include "core/render/render_plan.hpp"
#include "core/render/srgb_codec.hpp"

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define AERIAL_STREAM_STORES 1
#else
#define AERIAL_STREAM_STORES 0
#endif
