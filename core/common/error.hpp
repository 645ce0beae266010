// Errors raised by core. capi maps each Kind to an aerial_status; core never sees the C ABI.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace aerial {

enum class ErrorKind {
  InvalidArgument,  // NULL, NaN/inf, wrong size or value
  OutOfDomain,      // finite but outside a model's domain
  BufferTooSmall,
  Io,
  Parse,
  NotFound,
  NoData,
  NotConverged,
  Unsupported,
  OutOfMemory,  // an allocation failed (std::bad_alloc where the message can say what was asked)
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }

 private:
  ErrorKind kind_;
};

// Builds a message from stream pieces: fail(ErrorKind::InvalidArgument, "turbidity = ", t, " < 1").
template <typename... Parts>
[[noreturn]] void fail(ErrorKind kind, const Parts&... parts) {
  std::ostringstream os;
  os.precision(17);
  (os << ... << parts);
  throw Error(kind, os.str());
}

}  // namespace aerial
