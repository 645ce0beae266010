// Status names, thread-local error text, version queries, and the exception mapping.
#include <cstdint>
#include <cstring>
#include <iterator>
#include <new>
#include <opencv2/core.hpp>

#include "capi/src/firewall.hpp"
#include "core/common/bounded_file.hpp"
#include "core/common/image_view_check.hpp"

namespace aerial::capi {

static_assert(AERIAL_PIXEL_FORMAT_RGB8 == static_cast<int>(PixelFormat::RGB8));
static_assert(AERIAL_PIXEL_FORMAT_RGBA8 == static_cast<int>(PixelFormat::RGBA8));
static_assert(AERIAL_PIXEL_FORMAT_BGR8 == static_cast<int>(PixelFormat::BGR8));
static_assert(AERIAL_PIXEL_FORMAT_RGB32F == static_cast<int>(PixelFormat::RGB32F));
static_assert(AERIAL_PIXEL_FORMAT_RGBA32F == static_cast<int>(PixelFormat::RGBA32F));
static_assert(AERIAL_PIXEL_FORMAT_R32F == static_cast<int>(PixelFormat::R32F));
static_assert(AERIAL_PIXEL_FORMAT_R8 == static_cast<int>(PixelFormat::R8));
// transfer is translated by name (AERIAL_TRANSFER_FUNCTION_SRGB → Transfer::Srgb), not cast

namespace {
thread_local std::string t_last_error;
}

// Names by value (aerial.h).
static const char* const kStatusNames[] = {"AERIAL_OK",
                                           "AERIAL_ERROR_INVALID_ARGUMENT",
                                           "AERIAL_ERROR_OUT_OF_DOMAIN",
                                           "AERIAL_ERROR_BUFFER_TOO_SMALL",
                                           "AERIAL_ERROR_IO",
                                           "AERIAL_ERROR_PARSE",
                                           "AERIAL_ERROR_NOT_FOUND",
                                           "AERIAL_ERROR_NO_DATA",
                                           "AERIAL_ERROR_NOT_CONVERGED",
                                           "AERIAL_ERROR_UNSUPPORTED",
                                           "AERIAL_ERROR_OUT_OF_MEMORY",
                                           "AERIAL_ERROR_INTERNAL",
                                           "AERIAL_ERROR_BUSY"};
static_assert(std::size(kStatusNames) == AERIAL_ERROR_BUSY + 1);
static const char* const kPixelFormatNames[] = {"rgb8",    "rgba8", "bgr8", "rgb32f",
                                                "rgba32f", "r32f",  "r8"};
static_assert(std::size(kPixelFormatNames) == AERIAL_PIXEL_FORMAT_R8 + 1);
static const char* const kTransferNames[] = {"linear", "srgb"};
static const char* const kExrCompressionNames[] = {"none", "rle", "zips", "zip", "piz"};
static_assert(std::size(kExrCompressionNames) == AERIAL_EXR_COMPRESSION_PIZ + 1);

void clear_error() { t_last_error.clear(); }

const char* last_error_c_str() { return t_last_error.c_str(); }

aerial_status set_error(aerial_status status, const std::string& message) {
  t_last_error = message;
  return status;
}

static aerial_status status_of(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::InvalidArgument:
      return AERIAL_ERROR_INVALID_ARGUMENT;
    case ErrorKind::OutOfDomain:
      return AERIAL_ERROR_OUT_OF_DOMAIN;
    case ErrorKind::BufferTooSmall:
      return AERIAL_ERROR_BUFFER_TOO_SMALL;
    case ErrorKind::Io:
      return AERIAL_ERROR_IO;
    case ErrorKind::Parse:
      return AERIAL_ERROR_PARSE;
    case ErrorKind::NotFound:
      return AERIAL_ERROR_NOT_FOUND;
    case ErrorKind::NoData:
      return AERIAL_ERROR_NO_DATA;
    case ErrorKind::NotConverged:
      return AERIAL_ERROR_NOT_CONVERGED;
    case ErrorKind::Unsupported:
      return AERIAL_ERROR_UNSUPPORTED;
    case ErrorKind::OutOfMemory:
      return AERIAL_ERROR_OUT_OF_MEMORY;
  }
  return AERIAL_ERROR_INTERNAL;
}

const char* enum_name(const char* const* names, int n, std::int32_t value) {
  return value >= 0 && value < n ? names[value] : nullptr;
}

void enum_from_name(const char* const* names, int n, const char* name, std::int32_t* value,
                    const char* what) {
  check_not_null(name, "name");
  check_not_null(value, what);
  std::string known;
  for (int i = 0; i < n; ++i) {
    if (std::strcmp(names[i], name) == 0) {
      *value = i;
      return;
    }
    known += (i ? ", '" : "'") + std::string(names[i]) + "'";
  }
  fail(ErrorKind::NotFound, what, " name '", excerpt(name), "': expected one of ", known);
}

aerial_status handle_current_exception() {
  try {
    throw;
  } catch (const BusyError& e) {
    return set_error(AERIAL_ERROR_BUSY, e.message);
  } catch (const Error& e) {
    return set_error(status_of(e.kind()), e.what());
  } catch (const std::bad_alloc&) {
    return set_error(AERIAL_ERROR_OUT_OF_MEMORY, "out of memory");
  } catch (const cv::Exception& e) {
    if (e.code == cv::Error::StsNoMem)  // OpenCV's allocator failed
      return set_error(AERIAL_ERROR_OUT_OF_MEMORY,
                       std::string("out of memory (OpenCV: ") + e.what() + ")");
    return set_error(AERIAL_ERROR_INTERNAL, std::string("OpenCV: ") + e.what());
  } catch (const std::exception& e) {
    return set_error(AERIAL_ERROR_INTERNAL, std::string("internal error: ") + e.what());
  } catch (...) {
    return set_error(AERIAL_ERROR_INTERNAL, "internal error: unknown exception");
  }
}

aerial_status copy_string(const std::string& s, char* buffer, std::int32_t capacity,
                          const char* buffer_name) {
  check_not_null(buffer, buffer_name);
  if (capacity < static_cast<std::int64_t>(s.size()) + 1)
    fail(ErrorKind::BufferTooSmall, "capacity = ", capacity, ": ", buffer_name, " needs ",
         s.size() + 1, " bytes");
  std::memcpy(buffer, s.c_str(), s.size() + 1);
  return AERIAL_OK;
}

ImageView to_core_image_fields(const aerial_image_view* v, const char* name) {
  check_not_null(v, name);
  if (aerial_pixel_format_bytes(v->format) == 0)
    fail(ErrorKind::InvalidArgument, name, "->format = ", v->format, ": unknown pixel format");
  if (v->transfer != AERIAL_TRANSFER_FUNCTION_LINEAR &&
      v->transfer != AERIAL_TRANSFER_FUNCTION_SRGB)
    fail(ErrorKind::InvalidArgument, name, "->transfer = ", v->transfer,
         ": expected 0 (linear) or 1 (sRGB)");
  ImageView out;
  out.data = v->data;
  out.width = v->width;
  out.height = v->height;
  out.stride_bytes = v->stride_bytes;
  out.format = static_cast<PixelFormat>(v->format);
  out.transfer = v->transfer == AERIAL_TRANSFER_FUNCTION_SRGB ? Transfer::Srgb : Transfer::Linear;
  return out;
}

ImageView to_core_image(const aerial_image_view* v, const char* name) {
  const ImageView out = to_core_image_fields(v, name);
  check_image_view(out, name);
  return out;
}

}  // namespace aerial::capi

using namespace aerial::capi;

extern "C" {

const char* aerial_status_name(int32_t status) {
  return enum_name(kStatusNames, std::size(kStatusNames), status);
}

aerial_status aerial_status_from_name(const char* name, int32_t* status) {
  AERIAL_TRY
  enum_from_name(kStatusNames, std::size(kStatusNames), name, status, "status");
  AERIAL_CATCH
}

const char* aerial_last_error(void) { return last_error_c_str(); }

uint32_t aerial_abi_version(void) { return AERIAL_ABI_VERSION; }

const char* aerial_version_string(void) { return AERIAL_VERSION_STRING; }

uint32_t aerial_version_number(void) { return AERIAL_VERSION_NUMBER; }

const char* aerial_pixel_format_name(int32_t format) {
  return enum_name(kPixelFormatNames, std::size(kPixelFormatNames), format);
}

aerial_status aerial_pixel_format_from_name(const char* name, int32_t* format) {
  AERIAL_TRY
  enum_from_name(kPixelFormatNames, std::size(kPixelFormatNames), name, format, "format");
  AERIAL_CATCH
}

const char* aerial_transfer_function_name(int32_t transfer) {
  return enum_name(kTransferNames, std::size(kTransferNames), transfer);
}

aerial_status aerial_transfer_function_from_name(const char* name, int32_t* transfer) {
  AERIAL_TRY
  enum_from_name(kTransferNames, std::size(kTransferNames), name, transfer, "transfer");
  AERIAL_CATCH
}

const char* aerial_exr_compression_name(int32_t compression) {
  return enum_name(kExrCompressionNames, std::size(kExrCompressionNames), compression);
}

aerial_status aerial_exr_compression_from_name(const char* name, int32_t* compression) {
  AERIAL_TRY
  enum_from_name(kExrCompressionNames, std::size(kExrCompressionNames), name, compression,
                 "compression");
  AERIAL_CATCH
}

int32_t aerial_pixel_format_bytes(int32_t format) {
  switch (format) {
    case AERIAL_PIXEL_FORMAT_RGB8:
    case AERIAL_PIXEL_FORMAT_BGR8:
      return 3;
    case AERIAL_PIXEL_FORMAT_RGBA8:
      return 4;
    case AERIAL_PIXEL_FORMAT_RGB32F:
      return 12;
    case AERIAL_PIXEL_FORMAT_RGBA32F:
      return 16;
    case AERIAL_PIXEL_FORMAT_R32F:
      return 4;
    case AERIAL_PIXEL_FORMAT_R8:
      return 1;
    default:
      return 0;
  }
}
}
