// CPU rendering: Eq. 16, its inverse, Eq. 18 (core/context/aerial_perspective.hpp does the work;
// every rule on the options is core's: core/render/render_plan.hpp, check_render_options).
#include <climits>
#include <cstddef>

#include "capi/src/context.hpp"
#include "capi/src/firewall.hpp"
#include "core/context/aerial_perspective.hpp"

namespace aerial::capi {
namespace {

// Holds the translated optional views so RenderOptions can point at them.
struct Options {
  RenderOptions core;
  ImageView mask, azimuth;
};

void translate_options(const aerial_render_options* options, Options* out) {
  aerial_render_options d;
  aerial_render_options_defaults(&d);
  aerial_render_options o = d;
  if (options) {
    check_struct(options, "options");
    o = read_struct(options, d);
  }
  RenderOptions& c = out->core;
  if (o.exact != 0 && o.exact != 1)
    fail(ErrorKind::InvalidArgument, "options->exact = ", o.exact, ": expected 0 or 1");
  if (o.remove_fail_below_floor != 0 && o.remove_fail_below_floor != 1)
    fail(ErrorKind::InvalidArgument,
         "options->remove_fail_below_floor = ", o.remove_fail_below_floor, ": expected 0 or 1");
  c.exact = o.exact == 1;
  c.thread_count = o.thread_count;
  c.fail_below_floor = o.remove_fail_below_floor == 1;
  for (int i = 0; i < 3; ++i) {
    c.airlight_rgb[i] = o.airlight_rgb[i];
    c.target_airlight_rgb[i] = o.target_airlight_rgb[i];
  }
  c.remove_gamma_floor = o.remove_gamma_floor;
  c.airlight_ring_rgb = o.airlight_ring_rgb;
  if (o.airlight_ring_count < 0 || o.airlight_ring_count > 65536)
    fail(ErrorKind::InvalidArgument, "options->airlight_ring_count = ", o.airlight_ring_count,
         ": must be in [1, 65536] with a ring, 0 without");
  c.airlight_ring_count = static_cast<int>(o.airlight_ring_count);
  if (o.mask) {
    out->mask = to_core_image_fields(o.mask, "options->mask");
    c.mask = &out->mask;
  }
  if (o.view_azimuth) {
    out->azimuth = to_core_image_fields(o.view_azimuth, "options->view_azimuth");
    c.view_azimuth = &out->azimuth;
  }
}

// The report into the caller's (whole versions inside its struct_size); pixels whose result
// exceeds FLT_MAX are also a warning in the thread's message (the call succeeds).
void write_report(const RenderReport& r, aerial_render_report* report) {
  if (r.pixels_overflowed > 0)
    set_error(AERIAL_OK, std::to_string(r.pixels_overflowed) +
                             " pixels: their result exceeds FLT_MAX (the largest float) and was "
                             "written as FLT_MAX (report->pixels_overflowed)");
  if (report == nullptr) return;
  aerial_render_report out{};
  out.pixels_processed = r.pixels_processed;
  out.pixels_skipped = r.pixels_skipped;
  out.skip_distance_m = r.skip_distance_m;
  out.pixels_below_floor = r.pixels_below_floor;
  out.pixels_overflowed = r.pixels_overflowed;
  write_struct(out, report);
}

void check_report(const aerial_render_report* report) {
  if (report != nullptr) check_struct(report, "report");
}

// Shared body of aerial_render_apply and aerial_render_remove: translate, run `op` (a core
// kernel), report.
template <typename Op>
void run_single_atmosphere(Op op, const aerial_context* context,
                           const aerial_atmosphere* atmosphere, const aerial_image_view* src,
                           const aerial_image_view* depth, aerial_image_view* dst,
                           const aerial_render_options* options, aerial_render_report* report) {
  const ContextUse ctx(context, "context");
  const Atmosphere a = to_core_atmosphere(atmosphere, "atmosphere");
  const ImageView s = to_core_image_fields(src, "src");
  const ImageView d = to_core_image_fields(depth, "depth");
  const ImageView t = to_core_image_fields(dst, "dst");
  Options o;
  translate_options(options, &o);
  check_report(report);
  write_report(op(*ctx, a, s, d, t, o.core), report);
}

}  // namespace
}  // namespace aerial::capi

using namespace aerial;
using namespace aerial::capi;

extern "C" {

aerial_status aerial_render_options_defaults(aerial_render_options* o) {
  AERIAL_TRY
  check_not_null(o, "options");
  const RenderOptions c;  // core's defaults are the ABI's
  *o = aerial_render_options{};
  o->struct_size = sizeof(*o);
  o->exact = c.exact ? 1 : 0;
  o->thread_count = c.thread_count;
  for (int i = 0; i < 3; ++i) {
    o->airlight_rgb[i] = c.airlight_rgb[i];
    o->target_airlight_rgb[i] = c.target_airlight_rgb[i];
  }
  o->airlight_ring_rgb = nullptr;  // c.airlight_ring_rgb, c.view_azimuth, c.mask: none
  o->airlight_ring_count = c.airlight_ring_count;
  o->view_azimuth = nullptr;
  o->mask = nullptr;
  o->remove_gamma_floor = c.remove_gamma_floor;
  o->remove_fail_below_floor = c.fail_below_floor ? 1 : 0;
  AERIAL_CATCH
}

aerial_status aerial_render_report_defaults(aerial_render_report* report) {
  AERIAL_TRY
  check_not_null(report, "report");
  *report = aerial_render_report{};
  report->struct_size = sizeof(*report);
  AERIAL_CATCH
}

aerial_status aerial_render_apply(const aerial_context* context,
                                  const aerial_atmosphere* atmosphere, const aerial_image_view* src,
                                  const aerial_image_view* depth, aerial_image_view* dst,
                                  const aerial_render_options* options,
                                  aerial_render_report* report) {
  AERIAL_TRY
  run_single_atmosphere(apply_aerial_perspective, context, atmosphere, src, depth, dst, options,
                        report);
  AERIAL_CATCH
}

aerial_status aerial_render_remove(const aerial_context* context,
                                   const aerial_atmosphere* atmosphere,
                                   const aerial_image_view* src, const aerial_image_view* depth,
                                   aerial_image_view* dst, const aerial_render_options* options,
                                   aerial_render_report* report) {
  AERIAL_TRY
  run_single_atmosphere(remove_aerial_perspective, context, atmosphere, src, depth, dst, options,
                        report);
  AERIAL_CATCH
}

aerial_status aerial_render_transfer(const aerial_context* context, const aerial_atmosphere* from,
                                     const aerial_atmosphere* to, const aerial_image_view* src,
                                     const aerial_image_view* depth, aerial_image_view* dst,
                                     const aerial_render_options* options,
                                     aerial_render_report* report) {
  AERIAL_TRY
  const ContextUse ctx(context, "context");
  const Atmosphere a = to_core_atmosphere(from, "from");
  const Atmosphere b = to_core_atmosphere(to, "to");
  const ImageView s = to_core_image_fields(src, "src");
  const ImageView d = to_core_image_fields(depth, "depth");
  const ImageView t = to_core_image_fields(dst, "dst");
  Options o;
  translate_options(options, &o);
  check_report(report);
  write_report(transfer_aerial_perspective(*ctx, a, b, s, d, t, o.core), report);
  AERIAL_CATCH
}

}  // extern "C"
