#include "core/context/aerial_perspective.hpp"

#include "core/render/render_plan.hpp"

namespace aerial {

RenderReport apply_aerial_perspective(const Context& context, const Atmosphere& atmosphere,
                                      const ImageView& src, const ImageView& depth,
                                      const ImageView& dst, const RenderOptions& options) {
  const int threads = render::render_thread_count(options, context.thread_count());
  auto a = context.render_cache().get(context.response(), atmosphere);
  return render_aerial_perspective(RenderOp::Apply, *a, nullptr, src, depth, dst, options, threads);
}

RenderReport remove_aerial_perspective(const Context& context, const Atmosphere& atmosphere,
                                       const ImageView& src, const ImageView& depth,
                                       const ImageView& dst, const RenderOptions& options) {
  const int threads = render::render_thread_count(options, context.thread_count());
  auto a = context.render_cache().get(context.response(), atmosphere);
  return render_aerial_perspective(RenderOp::Remove, *a, nullptr, src, depth, dst, options,
                                   threads);
}

RenderReport transfer_aerial_perspective(const Context& context, const Atmosphere& from,
                                         const Atmosphere& to, const ImageView& src,
                                         const ImageView& depth, const ImageView& dst,
                                         const RenderOptions& options) {
  const int threads = render::render_thread_count(options, context.thread_count());
  auto a = context.render_cache().get(context.response(), from);
  auto b = context.render_cache().get(context.response(), to);
  return render_aerial_perspective(RenderOp::Transfer, *a, b.get(), src, depth, dst, options,
                                   threads);
}

}  // namespace aerial
