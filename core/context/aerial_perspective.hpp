// CPU rendering of aerial perspective through a context (render_image.hpp describes the
// operations): Eq. 16 (apply), its inverse (remove) and Eq. 18 (transfer), with the context's
// camera response, thread count and render cache (per-atmosphere tables, built on first use).
#pragma once

#include "core/atmosphere/atmosphere.hpp"
#include "core/common/image_view.hpp"
#include "core/context/context.hpp"
#include "core/render/render_image.hpp"

namespace aerial {

// Eq. 16 through `atmosphere` (tables from the context's render cache). options.thread_count 0:
// the context's.
RenderReport apply_aerial_perspective(const Context& context, const Atmosphere& atmosphere,
                                      const ImageView& src, const ImageView& depth,
                                      const ImageView& dst, const RenderOptions& options);
RenderReport remove_aerial_perspective(const Context& context, const Atmosphere& atmosphere,
                                       const ImageView& src, const ImageView& depth,
                                       const ImageView& dst, const RenderOptions& options);
RenderReport transfer_aerial_perspective(const Context& context, const Atmosphere& from,
                                         const Atmosphere& to, const ImageView& src,
                                         const ImageView& depth, const ImageView& dst,
                                         const RenderOptions& options);

}  // namespace aerial
