#include "bracket.hpp"

#include <algorithm>

namespace aerial_tools {

void check_bracket(const std::vector<Frame>& frames, const CodeRange& range) {
  if (range.dark < 0 || range.dark > 254)
    fail<InvalidArgument>("dark_code = ", range.dark, ": must be in [0, 254]");
  if (range.clip <= range.dark || range.clip > 255)
    fail<InvalidArgument>("clip_code = ", range.clip, ": must be in (dark_code = ", range.dark,
                          ", 255]");
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    if (!f.data) fail<InvalidArgument>("frames[", i, "].data is NULL");
    if (f.channels != 3 && f.channels != 4)
      fail<InvalidArgument>("frames[", i, "].channels = ", f.channels, ": expected 3 or 4");
    if (f.width < 1 || f.height < 1 || f.width > 65536 || f.height > 65536)
      fail<InvalidArgument>("frames[", i, "] size ", f.width, "x", f.height,
                            ": must be in [1, 65536]");
    if (f.stride_bytes < static_cast<std::int64_t>(f.width) * f.channels)
      fail<InvalidArgument>("frames[", i, "].stride_bytes = ", f.stride_bytes, ": below width x ",
                            "channels = ", static_cast<std::int64_t>(f.width) * f.channels);
    if (f.width != frames[0].width || f.height != frames[0].height)
      fail<InvalidArgument>("frames[", i, "] is ", f.width, "x", f.height, ", frames[0] ",
                            frames[0].width, "x", frames[0].height,
                            ": a bracket's frames must have one size");
  }
}

}  // namespace aerial_tools
