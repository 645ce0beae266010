// The exception firewall and argument helpers shared by every extern "C" entry point.
// Pattern (after OIDN's api.cpp):
//   aerial_status aerial_x(...) {
//     AERIAL_TRY
//       check_not_null(out, "out");
//       ...core call...
//     AERIAL_CATCH
//   }
// AERIAL_TRY clears the thread-local error; AERIAL_CATCH maps aerial::Error kinds to statuses,
// std::bad_alloc to AERIAL_ERROR_OUT_OF_MEMORY, cv::Exception and everything else to
// AERIAL_ERROR_INTERNAL, keeping the message. Nothing escapes.
#pragma once

#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <string>

#include "aerial/aerial.h"
#include "core/common/error.hpp"
#include "core/common/image_view.hpp"

namespace aerial {
struct OwnedImage;
}

namespace aerial::capi {

void clear_error();
const char* last_error_c_str();
aerial_status set_error(aerial_status status, const std::string& message);
aerial_status handle_current_exception();  // call only inside a catch block

inline void check_not_null(const void* p, const char* name) {
  if (p == nullptr) fail(ErrorKind::InvalidArgument, name, " is NULL");
}

// Options structs: non-NULL and struct_size at least the first version's size (the prefix up to
// and including `min_field_end`). A larger struct_size (newer caller) is accepted.
template <typename T>
void check_struct(const T* p, const char* name, std::size_t min_size = sizeof(T)) {
  check_not_null(p, name);
  const std::uint32_t size = p->struct_size;
  if (size < min_size || size > (1u << 20))
    fail(ErrorKind::InvalidArgument, name, "->struct_size = ", size, ": expected ", sizeof(T),
         " (fill it with the matching aerial_*_defaults())");
}

// Copy a caller struct of possibly smaller (older) size over defaults. For a struct that takes
// older sizes (check_struct's min_size below sizeof), `field_ends` lists the end offset of the
// first version and of each field appended after it, ascending: only whole fields are read, so a
// size that cuts a field leaves that field at its default instead of mixing the caller's bytes
// into it (tests/c/struct_size_probe_test.c).
template <typename T>
T read_struct(const T* p, const T& defaults, std::initializer_list<std::size_t> field_ends = {}) {
  T out = defaults;
  const std::size_t size = p->struct_size;
  std::size_t n = size < sizeof(T) ? size : sizeof(T);
  if (n < sizeof(T) && field_ends.size() > 0) {
    std::size_t whole = 0;
    for (std::size_t e : field_ends)
      if (e <= n) whole = e;
    n = whole;
  }
  std::memcpy(&out, p, n);
  out.struct_size = sizeof(T);
  return out;
}

// aerial_image_view → aerial::ImageView: the enums checked and mapped, then every field validated
// (core/common/image_view_check.hpp: the one validation).
ImageView to_core_image(const aerial_image_view* v, const char* name);
// The same without the field validation, for entry points whose core function validates the view
// itself (the render calls: core/render/render_plan.cpp), so that each view is validated once.
ImageView to_core_image_fields(const aerial_image_view* v, const char* name);

// Hands a core-owned image to a C caller without a copy: its malloc'd pixels (freed by
// aerial_image_free) and their layout into *out.
void export_owned_image(OwnedImage&& image, aerial_image_view* out);

aerial_status copy_string(const std::string& s, char* buffer, std::int32_t capacity,
                          const char* buffer_name);

}  // namespace aerial::capi

#define AERIAL_TRY \
  try {            \
    ::aerial::capi::clear_error();
#define AERIAL_CATCH                                   \
  return AERIAL_OK;                                    \
  }                                                    \
  catch (...) {                                        \
    return ::aerial::capi::handle_current_exception(); \
  }
