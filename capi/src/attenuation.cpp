// Attenuation Γ_c(s) and LUTs.
#include "core/render/attenuation.hpp"

#include <cstddef>

#include "capi/src/context.hpp"
#include "capi/src/firewall.hpp"
#include "core/io/lut_exr.hpp"
#include "core/render/lut.hpp"

using namespace aerial;
using namespace aerial::capi;

static_assert(AERIAL_LUT_LAYOUT_DISTANCE == static_cast<int>(LutLayout::Distance));
static_assert(AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY ==
              static_cast<int>(LutLayout::DistanceTurbidity));
static_assert(AERIAL_LUT_LAYOUT_DISTANCE_ELEVATION ==
              static_cast<int>(LutLayout::DistanceElevation));
static_assert(AERIAL_TEXEL_FORMAT_RGBA32F == static_cast<int>(TexelFormat::Rgba32f));
static_assert(AERIAL_TEXEL_FORMAT_RGBA16F == static_cast<int>(TexelFormat::Rgba16f));
static_assert(AERIAL_LUT_ROW_ORDER_TOP_DOWN == static_cast<int>(LutRowOrder::TopDown));
static_assert(AERIAL_LUT_ROW_ORDER_BOTTOM_UP == static_cast<int>(LutRowOrder::BottomUp));

namespace {

LutDesc to_core_lut(const aerial_lut_desc* desc) {
  check_struct(desc, "desc");
  aerial_lut_desc defaults;
  aerial_lut_desc_defaults(&defaults);
  const aerial_lut_desc full = read_struct(desc, defaults);
  const aerial_lut_desc* d = &full;
  LutDesc o;
  o.layout = static_cast<LutLayout>(d->layout);
  o.width = d->width;
  o.height = d->layout == AERIAL_LUT_LAYOUT_DISTANCE ? 1 : d->height;
  o.format = static_cast<TexelFormat>(d->texel_format);
  o.max_distance_m = d->max_distance_m;
  o.turbidity_min = d->turbidity_min;
  o.turbidity_max = d->turbidity_max;
  o.elevation_min_rad = d->elevation_min_rad;
  o.elevation_max_rad = d->elevation_max_rad;
  o.row_order = static_cast<LutRowOrder>(d->row_order);
  check_lut_desc(o);
  return o;
}

}  // namespace

extern "C" {

aerial_status aerial_attenuation_compute(const aerial_context* context,
                                         const aerial_atmosphere* atmosphere, double elevation_rad,
                                         const double* distance_m, int64_t count,
                                         double* gamma_rgb) {
  AERIAL_TRY
  const ContextUse c(context, "context");
  const Atmosphere a = to_core_atmosphere(atmosphere, "atmosphere");
  gamma_at_distances(c->response(), a, elevation_rad, distance_m, count, gamma_rgb);
  AERIAL_CATCH
}

aerial_status aerial_attenuation_compute_reference(const aerial_context* context,
                                                   const aerial_atmosphere* atmosphere,
                                                   double elevation_rad, const double* distance_m,
                                                   int64_t count, double* gamma_rgb) {
  AERIAL_TRY
  const ContextUse c(context, "context");
  const Atmosphere a = to_core_atmosphere(atmosphere, "atmosphere");
  gamma_reference_at_distances(c->camera(), a, elevation_rad, distance_m, count, gamma_rgb);
  AERIAL_CATCH
}

aerial_status aerial_lut_layout_from_name(const char* name, int32_t* layout) {
  AERIAL_TRY
  check_not_null(name, "name");
  check_not_null(layout, "layout");
  const std::string n(name);
  if (n == "distance")
    *layout = AERIAL_LUT_LAYOUT_DISTANCE;
  else if (n == "distance-turbidity")
    *layout = AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY;
  else if (n == "distance-elevation")
    *layout = AERIAL_LUT_LAYOUT_DISTANCE_ELEVATION;
  else
    fail(ErrorKind::NotFound, "layout '", n,
         "': expected distance, distance-turbidity or distance-elevation");
  AERIAL_CATCH
}

const char* aerial_texel_format_name(int32_t texel_format) {
  static const char* const names[] = {"rgba32f", "rgba16f"};
  return enum_name(names, 2, texel_format);
}

aerial_status aerial_texel_format_from_name(const char* name, int32_t* texel_format) {
  AERIAL_TRY
  static const char* const names[] = {"rgba32f", "rgba16f"};
  enum_from_name(names, 2, name, texel_format, "texel_format");
  AERIAL_CATCH
}

const char* aerial_lut_row_order_name(int32_t row_order) {
  static const char* const names[] = {"top-down", "bottom-up"};
  return enum_name(names, 2, row_order);
}

aerial_status aerial_lut_row_order_from_name(const char* name, int32_t* row_order) {
  AERIAL_TRY
  static const char* const names[] = {"top-down", "bottom-up"};
  enum_from_name(names, 2, name, row_order, "row_order");
  AERIAL_CATCH
}

const char* aerial_lut_layout_name(int32_t layout) {
  switch (layout) {
    case AERIAL_LUT_LAYOUT_DISTANCE:
      return "distance";
    case AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY:
      return "distance-turbidity";
    case AERIAL_LUT_LAYOUT_DISTANCE_ELEVATION:
      return "distance-elevation";
    default:
      return nullptr;
  }
}

aerial_status aerial_lut_desc_defaults(aerial_lut_desc* d) {
  AERIAL_TRY
  check_not_null(d, "desc");
  const LutDesc c;
  d->struct_size = sizeof(*d);
  d->layout = static_cast<int32_t>(c.layout);
  d->width = c.width;
  d->height = c.height;
  d->texel_format = static_cast<int32_t>(c.format);
  d->max_distance_m = c.max_distance_m;
  d->turbidity_min = c.turbidity_min;
  d->turbidity_max = c.turbidity_max;
  d->elevation_min_rad = c.elevation_min_rad;
  d->elevation_max_rad = c.elevation_max_rad;
  d->row_order = static_cast<int32_t>(c.row_order);
  AERIAL_CATCH
}

aerial_status aerial_lut_size_bytes(const aerial_lut_desc* desc, uint64_t* size_bytes) {
  AERIAL_TRY
  const LutDesc d = to_core_lut(desc);
  check_not_null(size_bytes, "size_bytes");
  *size_bytes = lut_size_bytes(d);
  AERIAL_CATCH
}

aerial_status aerial_lut_fill(const aerial_context* context, const aerial_atmosphere* atmosphere,
                              const aerial_lut_desc* desc, void* texels, uint64_t capacity_bytes) {
  AERIAL_TRY
  const ContextUse c(context, "context");
  const LutDesc d = to_core_lut(desc);
  aerial_atmosphere probe;
  check_struct(atmosphere, "atmosphere");
  probe = *atmosphere;
  if (d.layout == LutLayout::DistanceTurbidity) probe.turbidity = d.turbidity_min;  // ignored
  const Atmosphere a = to_core_atmosphere(&probe, "atmosphere");
  check_not_null(texels, "texels");
  const std::uint64_t need = lut_size_bytes(d);
  if (capacity_bytes < need)
    fail(ErrorKind::BufferTooSmall, "capacity_bytes = ", capacity_bytes, ": the ", d.width, "x",
         lut_rows(d), " LUT needs ", need, " bytes");
  fill_lut(c->response(), a, d, texels);
  AERIAL_CATCH
}

aerial_status aerial_lut_texel_to_params(const aerial_lut_desc* desc, double x, double y,
                                         double* distance_m, double* row_parameter) {
  AERIAL_TRY
  const LutDesc d = to_core_lut(desc);
  check_not_null(distance_m, "distance_m");
  check_not_null(row_parameter, "row_parameter");
  const auto p = lut_texel_params(d, x, y);
  *distance_m = p[0];
  *row_parameter = p[1];
  AERIAL_CATCH
}

aerial_status aerial_lut_params_to_uv(const aerial_lut_desc* desc, double distance_m,
                                      double row_parameter, double* u_tex, double* v_tex) {
  AERIAL_TRY
  const LutDesc d = to_core_lut(desc);
  check_not_null(u_tex, "u_tex");
  check_not_null(v_tex, "v_tex");
  const auto uv = lut_texture_coordinates(d, distance_m, row_parameter);
  *u_tex = uv[0];
  *v_tex = uv[1];
  AERIAL_CATCH
}

aerial_status aerial_lut_write_exr(const aerial_lut_desc* desc, const void* texels,
                                   const char* path) {
  AERIAL_TRY
  const LutDesc d = to_core_lut(desc);
  check_not_null(texels, "texels");
  check_not_null(path, "path");
  write_lut_exr(d, texels, path, aerial_version_string());
  AERIAL_CATCH
}

}  // extern "C"
