// C ABI: solar position, UTC parsing and sun detection (shims over core/sun).
#include <cstring>
#include <string>
#include <vector>

#include "capi/src/projection_convert.hpp"
#include "core/sun/geometry_from_sun.hpp"
#include "core/sun/solar_position.hpp"
#include "core/sun/sun_detect.hpp"
#include "core/sun/utc_time.hpp"

namespace aerial::capi {
namespace {
aerial_sun_query query_defaults() {
  aerial_sun_query q;
  std::memset(&q, 0, sizeof q);
  q.struct_size = sizeof q;
  const SolarQuery c;  // core's defaults are the ABI's
  q.unix_time_s = c.unix_time_s;
  q.latitude_deg = c.latitude_deg;
  q.longitude_deg = c.longitude_deg;
  q.elevation_m = c.elevation_m;
  q.pressure_mbar = c.pressure_mbar;
  q.temperature_c = c.temperature_c;
  q.delta_t_s = c.delta_t_s;
  return q;
}
aerial_sun_fit_options sun_fit_options_defaults() {
  aerial_sun_fit_options o;
  std::memset(&o, 0, sizeof o);
  o.struct_size = sizeof o;
  const GeometryFromSunOptions c;  // core's defaults are the ABI's
  o.latitude_deg = c.latitude_deg;
  o.longitude_deg = c.longitude_deg;
  o.elevation_m = c.elevation_m;
  o.width = c.width;
  o.height = c.height;
  o.max_clock_offset_h = c.max_clock_offset_h;
  return o;
}
}  // namespace
}  // namespace aerial::capi

using namespace aerial;
using namespace aerial::capi;

extern "C" {

aerial_status aerial_sun_query_defaults(aerial_sun_query* query) {
  AERIAL_TRY
  check_not_null(query, "query");
  *query = query_defaults();
  AERIAL_CATCH
}

aerial_status aerial_sun_position_defaults(aerial_sun_position* position) {
  AERIAL_TRY
  check_not_null(position, "position");
  std::memset(position, 0, sizeof(*position));
  position->struct_size = sizeof(*position);
  AERIAL_CATCH
}

aerial_status aerial_sun_position_compute(const aerial_sun_query* query,
                                          aerial_sun_position* position) {
  AERIAL_TRY
  check_struct(query, "query");
  check_struct(position, "position");
  const aerial_sun_query q = read_struct(query, query_defaults());
  SolarQuery c;
  c.unix_time_s = q.unix_time_s;
  c.latitude_deg = q.latitude_deg;
  c.longitude_deg = q.longitude_deg;
  c.elevation_m = q.elevation_m;
  c.pressure_mbar = q.pressure_mbar;
  c.temperature_c = q.temperature_c;
  c.delta_t_s = q.delta_t_s;
  const SolarPosition s = solar_position(c);
  position->zenith_rad = s.zenith_rad;
  position->azimuth_rad = s.azimuth_rad;
  position->apparent_zenith_rad = s.apparent_zenith_rad;
  AERIAL_CATCH
}

aerial_status aerial_sun_fit_options_defaults(aerial_sun_fit_options* options) {
  AERIAL_TRY
  check_not_null(options, "options");
  *options = sun_fit_options_defaults();
  AERIAL_CATCH
}

aerial_status aerial_sun_fit_result_defaults(aerial_sun_fit_result* result) {
  AERIAL_TRY
  check_not_null(result, "result");
  std::memset(result, 0, sizeof(*result));
  result->struct_size = sizeof(*result);
  AERIAL_CATCH
}

aerial_status aerial_projection_fit_to_sun(const aerial_sun_fix* fixes, int64_t count,
                                           const aerial_sun_fit_options* options,
                                           aerial_projection* projection,
                                           aerial_sun_fit_result* result) {
  AERIAL_TRY
  check_struct(options, "options");
  check_struct(projection, "projection");
  check_struct(result, "result");
  if (count < 0 || count > (int64_t{1} << 20))
    fail(ErrorKind::InvalidArgument, "count = ", count, ": must be in [0, 2^20]");
  if (count > 0) check_not_null(fixes, "fixes");
  const aerial_sun_fit_options o = read_struct(options, sun_fit_options_defaults());
  GeometryFromSunOptions c;
  c.latitude_deg = o.latitude_deg;
  c.longitude_deg = o.longitude_deg;
  c.elevation_m = o.elevation_m;
  c.width = o.width;
  c.height = o.height;
  c.max_clock_offset_h = o.max_clock_offset_h;
  std::vector<SunFix> f(static_cast<std::size_t>(count));
  for (int64_t i = 0; i < count; ++i) f[i] = {fixes[i].unix_time_s, fixes[i].x, fixes[i].y};
  const GeometryFromSun g = fit_geometry_from_sun(f, c);
  aerial_projection p = projection_defaults();
  p.kind = static_cast<int32_t>(g.projection.kind);
  p.width = g.projection.width;
  p.height = g.projection.height;
  p.fov_rad = g.projection.fov_rad;
  p.north_rad = g.projection.north_rad;
  p.center_offset_px[0] = g.projection.center_offset_px[0];
  p.center_offset_px[1] = g.projection.center_offset_px[1];
  p.radius_px = g.projection.radius_px;
  p.mirrored = g.projection.mirrored ? 1 : 0;
  *projection = p;
  aerial_sun_fit_result r;
  std::memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  r.clock_offset_h = g.clock_offset_h;
  r.pixels_per_rad = g.pixels_per_rad;
  r.rms_px = g.rms_px;
  r.rms_rad = g.rms_rad;
  r.fix_count = g.fixes;
  *result = r;
  AERIAL_CATCH
}

aerial_status aerial_utc_parse(const char* text, double* unix_time_s) {
  AERIAL_TRY
  check_not_null(text, "text");
  check_not_null(unix_time_s, "unix_time_s");
  *unix_time_s = parse_utc_iso8601(text);
  AERIAL_CATCH
}

aerial_status aerial_sun_detect(const aerial_image_view* sky, const aerial_projection* projection,
                                aerial_direction* sun, double* confidence) {
  AERIAL_TRY
  const ImageView frame = to_core_image(sky, "sky");
  check_not_null(sun, "sun");
  check_not_null(confidence, "confidence");
  const Projector projector(to_core_projection(projection, "projection"));
  const SunDetection d = detect_sun(frame, projector);
  sun->zenith_rad = d.sun.zenith_rad;
  sun->azimuth_rad = d.sun.azimuth_rad;
  *confidence = d.confidence;
  AERIAL_CATCH
}

}  // extern "C"
