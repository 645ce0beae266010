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

#include <atomic>
#include <climits>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <string>

#include "aerial/aerial.h"
#include "capi/src/struct_versions.hpp"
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

// The public name of each struct with a struct_size, for the messages below.
#define AERIAL_STRUCT_NAME(T) \
  inline constexpr const char* struct_name(const T*) { return #T; }
AERIAL_STRUCT_NAME(aerial_atmosphere)
AERIAL_STRUCT_NAME(aerial_context_options)
AERIAL_STRUCT_NAME(aerial_camera_info)
AERIAL_STRUCT_NAME(aerial_lut_desc)
AERIAL_STRUCT_NAME(aerial_image_save_options)
AERIAL_STRUCT_NAME(aerial_projection)
AERIAL_STRUCT_NAME(aerial_sun_query)
AERIAL_STRUCT_NAME(aerial_sun_position)
AERIAL_STRUCT_NAME(aerial_estimate_options)
AERIAL_STRUCT_NAME(aerial_estimate_result)
AERIAL_STRUCT_NAME(aerial_tracker_options)
AERIAL_STRUCT_NAME(aerial_tracker_result)
AERIAL_STRUCT_NAME(aerial_sky_render_desc)
AERIAL_STRUCT_NAME(aerial_render_options)
AERIAL_STRUCT_NAME(aerial_render_report)
AERIAL_STRUCT_NAME(aerial_sun_fit_options)
AERIAL_STRUCT_NAME(aerial_sun_fit_result)
AERIAL_STRUCT_NAME(aerial_camera_profile_info)
AERIAL_STRUCT_NAME(aerial_sky_mask_options)
#undef AERIAL_STRUCT_NAME

// Structs with a struct_size (input or output): non-NULL, struct_size at least min_size (default:
// the end of T's first version, struct_versions.hpp) and at most this library's (a larger one comes
// from a newer aerial.h: refused, nothing is read or written).
template <typename T>
void check_struct(const T* p, const char* name, std::size_t min_size = min_struct_size<T>()) {
  check_not_null(p, name);
  const std::uint32_t size = p->struct_size;
  if (size > sizeof(T))
    fail(ErrorKind::InvalidArgument, struct_name(p), ".struct_size = ", size,
         " is larger than this library's ", sizeof(T),
         ": the program was built against a newer aerial.h (AERIAL_VERSION ", AERIAL_VERSION_STRING,
         "); run it with that library");
  if (size < min_size) {
    if (min_size == sizeof(T))
      fail(ErrorKind::InvalidArgument, name, "->struct_size = ", size, ": expected ", sizeof(T),
           " (fill it with the matching aerial_*_defaults())");
    fail(ErrorKind::InvalidArgument, name, "->struct_size = ", size, ": expected ", min_size,
         " (the first version's) to ", sizeof(T),
         " (fill it with the matching aerial_*_defaults())");
  }
}

// The part of a struct_size that holds whole versions of T (struct_versions.hpp): the largest
// version end not above it (sizeof for a size ≥ sizeof).
template <typename T>
std::size_t whole_versions(std::size_t size) {
  std::size_t whole = 0;
  for (std::size_t e : StructVersions<T>::ends)
    if (e <= size) whole = e;
  return whole;
}

// Copy a caller input struct of possibly smaller (older) size over defaults: only whole versions
// are read, so a size that cuts a version leaves its fields at their defaults instead of mixing the
// caller's bytes into them (tests/c/struct_size_probe_test.c).
template <typename T>
T read_struct(const T* p, const T& defaults) {
  T out = defaults;
  std::memcpy(&out, p, whole_versions<T>(p->struct_size));
  out.struct_size = sizeof(T);
  return out;
}

// Copy a filled output struct into the caller's, whole versions inside its struct_size (kept).
template <typename T>
void write_struct(const T& filled, T* p) {
  const std::uint32_t size = p->struct_size;
  std::memcpy(p, &filled, whole_versions<T>(size));
  p->struct_size = size;
}

// aerial_image_view → aerial::ImageView: the enums checked and mapped, then every field validated
// (core/common/image_view_check.hpp: the one validation).
ImageView to_core_image(const aerial_image_view* v, const char* name);
// The same without the field validation, for entry points whose core function validates the view
// itself (the render calls: core/render/render_plan.cpp), so that each view is validated once.
ImageView to_core_image_fields(const aerial_image_view* v, const char* name);

// Hands a core-owned image to a C caller without a copy: a new aerial_image owning its malloc'd
// pixels (freed by aerial_image_destroy).
aerial_image* export_owned_image(OwnedImage&& image);

// A second call on a handle (tracker, video) while one runs, or a context changed while in use:
// AERIAL_ERROR_BUSY (handle_current_exception maps it). No core error kind: only the ABI has it.
struct BusyError {
  std::string message;
};

// Holds a handle's in-use flag for one call (acquire on entry, release on exit): a second caller
// meanwhile gets BusyError naming the handle.
class HandleUse {
 public:
  HandleUse(std::atomic<bool>& in_use, const char* name) : in_use_(in_use) {
    if (in_use_.exchange(true, std::memory_order_acquire))
      throw BusyError{std::string(name) +
                      " is in use by another thread (one call at a time on a tracker or video)"};
  }
  ~HandleUse() { in_use_.store(false, std::memory_order_release); }
  HandleUse(const HandleUse&) = delete;
  HandleUse& operator=(const HandleUse&) = delete;

 private:
  std::atomic<bool>& in_use_;
};

// The start of a handle's destruction: takes its in-use flag for good, so that a call on it from
// another thread meanwhile gets BusyError; while a call runs on it, BusyError and the handle
// stays as it is (destroy it again once that call has returned).
inline void claim_for_destroy(std::atomic<bool>& in_use, const char* name) {
  if (in_use.exchange(true, std::memory_order_acquire))
    throw BusyError{std::string(name) +
                    " is in use by another thread: not destroyed (destroy it once that call has "
                    "returned)"};
}

// A count or index (int64_t in the ABI) for core's int fields: beyond int's range it is refused
// naming `name`; within it, core checks its own bounds.
inline int to_core_count(std::int64_t v, const char* name) {
  if (v < INT32_MIN || v > INT32_MAX)
    fail(ErrorKind::InvalidArgument, name, " = ", v, ": out of range");
  return static_cast<int>(v);
}

// Enum names: names[v] is value v's (an array of n). enum_name: NULL outside [0, n).
// enum_from_name: the value whose name is `name`, else NotFound listing them (`what`: the enum).
const char* enum_name(const char* const* names, int n, std::int32_t value);
void enum_from_name(const char* const* names, int n, const char* name, std::int32_t* value,
                    const char* what);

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
