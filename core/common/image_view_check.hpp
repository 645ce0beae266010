// The one validation of an image view's fields, so that capi and core cannot apply
// different rules. Called once per view: by the C ABI's translation (capi/src/
// status.cpp, to_core_image) for the entry points whose core functions take views as given, and by
// the render planner (core/render/render_plan.cpp) for the render entry points, whose capi
// translation only maps the enums (to_core_image_fields).
#pragma once

#include "core/common/image_view.hpp"

namespace aerial {

constexpr int kMaxImageSide = 1 << 16;  // width and height in [1, 65536]

// InvalidArgument naming `name` unless: data is not NULL; width and height in [1, 65536]; the
// format is known; stride_bytes ≥ width × bytes per pixel; stride × (height − 1) + a row neither
// overflows nor runs past the end of the address space; float formats have data and stride 4-byte
// aligned.
void check_image_view(const ImageView& v, const char* name);

}  // namespace aerial
