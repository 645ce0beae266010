// Solar position from UTC time and place: NREL SPA (Reda & Andreas 2004/2008, NREL/TP-560-34302),
// quoted accuracy ±0.0003° over −2000..6000. Implemented from the report's algorithm
// (steps 3.1–3.15) with its tables (spa_terms.hpp).
#pragma once

namespace aerial {

struct SolarQuery {
  double unix_time_s = 0;    // UTC seconds since 1970-01-01T00:00:00Z (UT1 taken as UTC)
  double latitude_deg = 0;   // [-90, 90], north positive
  double longitude_deg = 0;  // [-180, 180], east positive
  double elevation_m = 0;    // observer elevation, [-10000, 100000]
  double pressure_mbar = 1013.25;
  double temperature_c = 12;
  double delta_t_s = 69.0;  // TT − UT1 (≈ 69 s in 2020, ±8000 accepted)
};

struct SolarPosition {
  double zenith_rad = 0;           // topocentric, no refraction
  double azimuth_rad = 0;          // clockwise from north, [0, 2π)
  double apparent_zenith_rad = 0;  // with the SPA refraction (Bennett-type, pressure/temperature)
};

// Throws InvalidArgument naming the field for non-finite or out-of-range input.
SolarPosition solar_position(const SolarQuery& query);

}  // namespace aerial
