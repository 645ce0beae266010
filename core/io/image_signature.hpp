// Image file signatures: the first bytes that name a file's format. A decoder accepts a file only
// by its own format's signature, whatever the file's name says, and names the format it found
// instead (a WebP or GIF named .png is refused, not decoded).
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

namespace aerial {

constexpr std::size_t kSignatureBytes = 12;  // enough for every format signature_format knows

// "PNG", "JPEG", "EXR", "WebP", "GIF", "BMP", "TIFF", "JPEG 2000", "PSD", "Radiance HDR", "QOI",
// "ICO", "PNM", or "" for none of them.
const char* signature_format(const unsigned char* bytes, std::size_t size);

// Throws naming the path, the format expected and what the bytes are instead: Unsupported for
// another known image format, Parse for bytes of no known format (an empty or cut file too).
[[noreturn]] void fail_signature(const std::string& path, const char* expected,
                                 const unsigned char* bytes, std::size_t size);

// Opens path for reading (a regular file of at most kMaxImageFileBytes, bounded_file.hpp) and
// checks that its first bytes are `expected`'s signature (one of signature_format's names): returns
// the file positioned at its start, or throws (as open_input_file, else as fail_signature) with
// nothing left open.
std::FILE* open_with_signature(const std::string& path, const char* expected);

}  // namespace aerial
