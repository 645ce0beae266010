// Status names, thread-local error text, version queries, and the exception mapping.
#include <cstdint>
#include <new>
#include <opencv2/core.hpp>

#include "capi/src/firewall.hpp"
#include "core/common/image_view_check.hpp"

namespace aerial::capi {

static_assert(AERIAL_PIXEL_RGB8 == static_cast<int>(PixelFormat::RGB8));
static_assert(AERIAL_PIXEL_RGBA8 == static_cast<int>(PixelFormat::RGBA8));
static_assert(AERIAL_PIXEL_BGR8 == static_cast<int>(PixelFormat::BGR8));
static_assert(AERIAL_PIXEL_RGB32F == static_cast<int>(PixelFormat::RGB32F));
static_assert(AERIAL_PIXEL_RGBA32F == static_cast<int>(PixelFormat::RGBA32F));
static_assert(AERIAL_PIXEL_R32F == static_cast<int>(PixelFormat::R32F));
static_assert(AERIAL_PIXEL_R8 == static_cast<int>(PixelFormat::R8));
// transfer is translated by name (AERIAL_TRANSFER_SRGB → Transfer::Srgb), not cast

namespace {
thread_local std::string t_last_error;
}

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
  }
  return AERIAL_ERROR_INTERNAL;
}

aerial_status handle_current_exception() {
  try {
    throw;
  } catch (const Error& e) {
    return set_error(status_of(e.kind()), e.what());
  } catch (const std::bad_alloc&) {
    return set_error(AERIAL_ERROR_OUT_OF_MEMORY, "out of memory");
  } catch (const cv::Exception& e) {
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
  if (v->transfer != AERIAL_TRANSFER_LINEAR && v->transfer != AERIAL_TRANSFER_SRGB)
    fail(ErrorKind::InvalidArgument, name, "->transfer = ", v->transfer,
         ": expected 0 (linear) or 1 (sRGB)");
  ImageView out;
  out.data = v->data;
  out.width = v->width;
  out.height = v->height;
  out.stride_bytes = v->stride_bytes;
  out.format = static_cast<PixelFormat>(v->format);
  out.transfer = v->transfer == AERIAL_TRANSFER_SRGB ? Transfer::Srgb : Transfer::Linear;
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

const char* aerial_status_name(aerial_status status) {
  switch (status) {
    case AERIAL_OK:
      return "AERIAL_OK";
    case AERIAL_ERROR_INVALID_ARGUMENT:
      return "AERIAL_ERROR_INVALID_ARGUMENT";
    case AERIAL_ERROR_OUT_OF_DOMAIN:
      return "AERIAL_ERROR_OUT_OF_DOMAIN";
    case AERIAL_ERROR_BUFFER_TOO_SMALL:
      return "AERIAL_ERROR_BUFFER_TOO_SMALL";
    case AERIAL_ERROR_IO:
      return "AERIAL_ERROR_IO";
    case AERIAL_ERROR_PARSE:
      return "AERIAL_ERROR_PARSE";
    case AERIAL_ERROR_NOT_FOUND:
      return "AERIAL_ERROR_NOT_FOUND";
    case AERIAL_ERROR_NO_DATA:
      return "AERIAL_ERROR_NO_DATA";
    case AERIAL_ERROR_NOT_CONVERGED:
      return "AERIAL_ERROR_NOT_CONVERGED";
    case AERIAL_ERROR_UNSUPPORTED:
      return "AERIAL_ERROR_UNSUPPORTED";
    case AERIAL_ERROR_OUT_OF_MEMORY:
      return "AERIAL_ERROR_OUT_OF_MEMORY";
    case AERIAL_ERROR_INTERNAL:
      return "AERIAL_ERROR_INTERNAL";
  }
  return "AERIAL_STATUS_UNKNOWN";
}

const char* aerial_last_error(void) { return last_error_c_str(); }

uint32_t aerial_abi_version(void) { return AERIAL_ABI_VERSION; }

const char* aerial_version_string(void) { return AERIAL_VERSION_STRING; }

int32_t aerial_pixel_format_bytes(int32_t format) {
  switch (format) {
    case AERIAL_PIXEL_RGB8:
    case AERIAL_PIXEL_BGR8:
      return 3;
    case AERIAL_PIXEL_RGBA8:
      return 4;
    case AERIAL_PIXEL_RGB32F:
      return 12;
    case AERIAL_PIXEL_RGBA32F:
      return 16;
    case AERIAL_PIXEL_R32F:
      return 4;
    case AERIAL_PIXEL_R8:
      return 1;
    default:
      return 0;
  }
}
}
