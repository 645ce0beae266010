// NREL SPA: the report's worked example (Reda & Andreas 2008, Table A5.1), refraction, and the UTC
// parser. A broader comparison against pvlib's SPA is tests/python/solar_position_pvlib.py.
#include "core/sun/solar_position.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/error.hpp"
#include "core/sun/utc_time.hpp"

namespace aerial {
namespace {

constexpr double kDeg = M_PI / 180.0;
// The report prints its results to 6 decimals of a degree; 1e-5° leaves room for the rounding.
constexpr double kReportTolDeg = 1e-5;

TEST(SolarPosition, ReportExample) {
  // 2003-10-17 12:30:30 local time, UTC−7, Golden CO; ΔT = 67 s, ΔUT1 = 0.
  SolarQuery q;
  q.unix_time_s = parse_utc_iso8601("2003-10-17T19:30:30Z");
  q.latitude_deg = 39.742476;
  q.longitude_deg = -105.1786;
  q.elevation_m = 1830.14;
  q.pressure_mbar = 820;
  q.temperature_c = 11;
  q.delta_t_s = 67;
  const SolarPosition s = solar_position(q);
  EXPECT_NEAR(s.apparent_zenith_rad / kDeg, 50.111622, kReportTolDeg);
  EXPECT_NEAR(s.zenith_rad / kDeg, 90.0 - 39.872046, kReportTolDeg);
  EXPECT_NEAR(s.azimuth_rad / kDeg, 194.340241, kReportTolDeg);
}

TEST(SolarPosition, RejectsBadInput) {
  SolarQuery q;
  q.latitude_deg = 91;
  EXPECT_THROW(solar_position(q), Error);
  q.latitude_deg = 0;
  q.unix_time_s = NAN;
  EXPECT_THROW(solar_position(q), Error);
}

TEST(UtcTime, ParsesIso8601) {
  EXPECT_DOUBLE_EQ(parse_utc_iso8601("1970-01-01T00:00:00Z"), 0.0);
  EXPECT_DOUBLE_EQ(parse_utc_iso8601("2013-05-27T15:45:00Z"), 1369669500.0);
  EXPECT_DOUBLE_EQ(parse_utc_iso8601("2013-05-27T17:45:00+02:00"), 1369669500.0);
  EXPECT_DOUBLE_EQ(parse_utc_iso8601("2000-02-29T00:00:00.25Z"), 951782400.25);
  EXPECT_DOUBLE_EQ(parse_utc_iso8601("2013-05-27T15:45Z"), 1369669500.0);
  for (const char* bad :
       {"", "2013-05-27", "2013-05-27T15:45:00", "2013-13-01T00:00:00Z", "2013-02-29T00:00:00Z",
        "2013-05-27T24:00:00Z", "2013-05-27T15:45:00Zx", "yesterday"}) {
    try {
      parse_utc_iso8601(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Parse) << bad;
    }
  }
}

}  // namespace
}  // namespace aerial
