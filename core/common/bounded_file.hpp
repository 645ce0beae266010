// Bounded input files. Every file the library reads is opened here: it must be a regular file
// (not a FIFO, a device such as /dev/zero, a directory or a socket; checked with fstat on the open
// descriptor, which is opened without blocking so a FIFO with no writer cannot hang the call), and
// its size must be within a cap named per kind of file. Whole-file readers read at most cap + 1
// bytes, so a file that grows while it is read is refused too.
//
// Messages name the argument and echo at most kMessageExcerptChars characters of any input
// (excerpt()).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace aerial {

// Caps on the size of each kind of input file, in bytes.
// Images (PNG, JPEG, EXR): 4 GiB. The decoders stream the file and their memory is bounded by the
// pixel limit (image_limits.hpp), not by this cap; an uncompressed RGBA float EXR at the default
// pixel limit is 2 GiB.
constexpr std::int64_t kMaxImageFileBytes = std::int64_t{1} << 32;
// Video files: 64 GiB (streamed frame by frame by the media component).
constexpr std::int64_t kMaxVideoFileBytes = std::int64_t{1} << 36;
// Camera sensitivity CSV (wavelength_nm,r,g,b): 1 MiB. A 0.1 nm table of 380–780 nm is 4,001 rows
// of about 40 bytes (160 KB).
constexpr std::int64_t kMaxCameraCsvBytes = std::int64_t{1} << 20;
// Calibration files (OpenCV YAML/XML/JSON FileStorage): 1 MiB. A Kannala–Brandt calibration is a
// 3×3 matrix and 4 coefficients (under 1 KB with comments).
constexpr std::int64_t kMaxCalibrationFileBytes = std::int64_t{1} << 20;

// At most this many bytes of an input (a CSV field, a flag's value) appear in a message; a path
// keeps up to kMessagePathChars. A longer one is cut (excerpt()).
constexpr std::size_t kMessageExcerptChars = 64;
constexpr std::size_t kMessagePathChars = 256;

// s when it has at most max_chars bytes; otherwise its first 3/4 and its last 1/4 of max_chars
// bytes (each cut at a UTF-8 character boundary) around "…", then its length:
// "xxxx…xx (100000 bytes)". The end is kept so that a path's file name still shows.
std::string excerpt(const std::string& s, std::size_t max_chars = kMessageExcerptChars);
inline std::string path_excerpt(const std::string& path) {
  return excerpt(path, kMessagePathChars);
}

// Opens `path` for reading: a regular file of at most cap_bytes bytes, else throws naming `what`
// and the path (Io: cannot be opened, or not a regular file; InvalidArgument: larger than the cap).
// Returns the stream positioned at the start; *size_bytes (optional) receives the file's size.
std::FILE* open_input_file(const std::string& path, const char* what, std::int64_t cap_bytes,
                           std::int64_t* size_bytes = nullptr);

// The whole content of `path`, opened as open_input_file does; at most cap_bytes are read (a file
// that grows past the cap while it is read is refused as larger than the cap).
std::string read_input_file(const std::string& path, const char* what, std::int64_t cap_bytes);

}  // namespace aerial
