// C ABI: solar position, UTC parsing and sun detection (shims over core/sun).
#include <cstring>
#include <string>

#include "capi/src/projection_convert.hpp"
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
