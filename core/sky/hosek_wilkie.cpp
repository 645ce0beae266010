#include "core/sky/hosek_wilkie.hpp"

#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>

#include "core/common/error.hpp"
#include "core/common/validate.hpp"
#include "core/sky/embedded_sky_data.hpp"

namespace aerial {
namespace {

// Stored order A B C D E F G I H → logical index A…I.
constexpr int kStoredToLogical[kHosekParams] = {0, 1, 2, 3, 4, 5, 6, 8, 7};

HosekTables parse_tables() {
  HosekTables t;
  std::memset(&t, 0, sizeof t);
  constexpr int kSkyCount = 2 * kHosekTurbidities * kHosekControlPoints * kHosekParams;  // 1080
  constexpr int kRadianceCount = 2 * kHosekTurbidities * kHosekControlPoints;            // 120
  int seen_sky[3] = {0, 0, 0}, seen_radiance[3] = {0, 0, 0};
  std::istringstream in(embedded::hosek_wilkie_xyz);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("array,", 0) == 0) continue;
    const std::size_t c1 = line.find(','), c2 = line.find(',', c1 + 1);
    if (c1 == std::string::npos || c2 == std::string::npos)
      fail(ErrorKind::Parse, "hosek_wilkie_xyz.csv: malformed line '", line, "'");
    const std::string name = line.substr(0, c1);
    const int index = std::atoi(line.c_str() + c1 + 1);
    const double value = std::strtod(line.c_str() + c2 + 1, nullptr);
    const bool sky = name.rfind("sky_", 0) == 0, rad = name.rfind("radiance_", 0) == 0;
    const char channel_letter = name.back();
    const int ch = channel_letter == 'X'   ? 0
                   : channel_letter == 'Y' ? 1
                   : channel_letter == 'Z' ? 2
                                           : -1;
    if ((!sky && !rad) || ch < 0)
      fail(ErrorKind::Parse, "hosek_wilkie_xyz.csv: unknown array '", name, "'");
    if (sky) {
      if (index < 0 || index >= kSkyCount) fail(ErrorKind::Parse, "hosek: sky index ", index);
      const int p = index % kHosekParams, c = (index / kHosekParams) % kHosekControlPoints;
      const int tb = (index / (kHosekParams * kHosekControlPoints)) % kHosekTurbidities;
      const int a = index / (kHosekParams * kHosekControlPoints * kHosekTurbidities);
      t.sky[ch][a][tb][c][kStoredToLogical[p]] = value;
      ++seen_sky[ch];
    } else {
      if (index < 0 || index >= kRadianceCount)
        fail(ErrorKind::Parse, "hosek: radiance index ", index);
      const int c = index % kHosekControlPoints,
                tb = (index / kHosekControlPoints) % kHosekTurbidities;
      const int a = index / (kHosekControlPoints * kHosekTurbidities);
      t.radiance[ch][a][tb][c] = value;
      ++seen_radiance[ch];
    }
  }
  for (int ch = 0; ch < 3; ++ch)
    if (seen_sky[ch] != kSkyCount || seen_radiance[ch] != kRadianceCount)
      fail(ErrorKind::Parse, "hosek_wilkie_xyz.csv: channel ", ch, " has ", seen_sky[ch],
           " sky and ", seen_radiance[ch], " radiance values (expected 1080 and 120)");
  return t;
}

}  // namespace

const HosekTables& hosek_tables() {
  static const HosekTables tables = parse_tables();
  return tables;
}

void check_hosek_domain(double turbidity, double albedo, double sun_elevation_rad) {
  require_range(turbidity, kHosekTurbidityMin, kHosekTurbidityMax, "turbidity");
  check_ground_albedo(albedo);
  require_finite(sun_elevation_rad, "sun elevation");
  if (sun_elevation_rad < 0 || sun_elevation_rad > M_PI / 2)
    fail(ErrorKind::OutOfDomain, "sun elevation = ", sun_elevation_rad,
         " rad: the Hosek-Wilkie model covers suns from the horizon to the zenith, [0, pi/2]");
}

std::array<double, 3> hosek_wilkie_xyz(double T, double albedo, double eta, double theta,
                                       double gamma) {
  check_hosek_domain(T, albedo, eta);
  require_range(theta, 0.0, M_PI / 2, "view_zenith_rad");
  require_range(gamma, 0.0, M_PI, "gamma_rad");
  const double ct = std::max(0.0, std::cos(theta)), cg = std::cos(gamma);
  std::array<double, 3> out{};
  for (int ch = 0; ch < 3; ++ch) {
    double p[kHosekParams + 1];
    hosek_channel_params(ch, T, albedo, eta, p);
    out[ch] = hosek_F(p, ct, gamma, cg) * p[kHosekParams];
  }
  return out;
}

std::array<double, 3> hosek_wilkie_sky_xyz(double T, double albedo, const Direction& sun,
                                           const Direction& view) {
  require_finite(sun.zenith_rad, "sun.zenith_rad");
  require_finite(view.zenith_rad, "view.zenith_rad");
  require_finite(view.azimuth_rad, "view.azimuth_rad");
  check_hosek_domain(T, albedo, M_PI / 2 - sun.zenith_rad);
  if (view.zenith_rad < 0 || view.zenith_rad > M_PI / 2)
    fail(ErrorKind::OutOfDomain, "view.zenith_rad = ", view.zenith_rad,
         ": the sky model needs a direction at or above the horizon, zenith in [0, pi/2]");
  const double gamma = angle_between(sun, view);
  return hosek_wilkie_xyz(T, albedo, M_PI / 2 - sun.zenith_rad, view.zenith_rad, gamma);
}

}  // namespace aerial
