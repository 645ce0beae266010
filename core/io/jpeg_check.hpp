// Truncated JPEG detection. libjpeg only warns ("Premature end of JPEG file") on
// a file cut short and OpenCV returns the decoded part padded with grey, which then fits as a
// sky. A complete JPEG has an EOI marker (FF D9) after its last start-of-scan (FF DA) marker.
#pragma once

#include <string>

namespace aerial {

// True when the file starts like a JPEG (FF D8 FF).
bool looks_like_jpeg(const std::string& path);

// Parse error naming the file when a JPEG has no EOI marker after its last scan. Other files and
// unreadable ones are left to the decoder (which names them).
void check_jpeg_complete(const std::string& path);

}  // namespace aerial
