#include "core/sun/solar_position.hpp"

#include <cmath>

#include "core/common/error.hpp"
#include "core/common/validate.hpp"
#include "core/sun/spa_terms.hpp"

namespace aerial {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr double kSunRadiusDeg = 0.26667;  // SPA: apparent solar radius for the refraction cut
constexpr double kAtmosRefractionDeg = 0.5667;

double wrap360(double deg) {
  const double d = std::fmod(deg, 360.0);
  return d < 0 ? d + 360.0 : d;
}

// Σ_i A_i·cos(B_i + C_i·JME) for one series (SPA Eq. 9).
template <std::size_t N>
double series(const spa::PeriodicTerm (&terms)[N], double jme) {
  double s = 0;
  for (const auto& t : terms) s += t.A * std::cos(t.B + t.C * jme);
  return s;
}

// (Σ_k S_k·JME^k) / 1e8 (SPA Eq. 10–11).
double combine(const double* s, int count, double jme) {
  double v = 0, p = 1;
  for (int k = 0; k < count; ++k, p *= jme) v += s[k] * p;
  return v / 1e8;
}

double poly3(double a0, double a1, double a2, double a3, double x) {
  return ((a3 * x + a2) * x + a1) * x + a0;
}

}  // namespace

SolarPosition solar_position(const SolarQuery& q) {
  require_finite(q.unix_time_s, "unix_time_s");
  require_range(q.latitude_deg, -90, 90, "latitude_deg");
  require_range(q.longitude_deg, -180, 180, "longitude_deg");
  require_range(q.elevation_m, -10000, 100000, "elevation_m");
  require_range(q.pressure_mbar, 0, 5000, "pressure_mbar");
  require_range(q.temperature_c, -273.15, 6000, "temperature_c");
  require_range(q.delta_t_s, -8000, 8000, "delta_t_s");
  // Years −2000..6000 (the SPA's validity): ±1.3e11 s around 1970.
  if (std::fabs(q.unix_time_s) > 1.3e11)
    fail(ErrorKind::OutOfDomain, "unix_time_s = ", q.unix_time_s,
         ": outside the SPA's validity (years -2000 to 6000)");

  // 3.1 Julian day (UT), ephemeris day (TT), centuries and millennia from J2000.0.
  const double jd = q.unix_time_s / 86400.0 + 2440587.5;
  const double jde = jd + q.delta_t_s / 86400.0;
  const double jc = (jd - 2451545.0) / 36525.0;
  const double jce = (jde - 2451545.0) / 36525.0;
  const double jme = jce / 10.0;

  // 3.2 Earth heliocentric longitude L, latitude B (deg) and radius R (AU).
  const double Ls[6] = {series(spa::kL0, jme), series(spa::kL1, jme), series(spa::kL2, jme),
                        series(spa::kL3, jme), series(spa::kL4, jme), series(spa::kL5, jme)};
  const double Bs[2] = {series(spa::kB0, jme), series(spa::kB1, jme)};
  const double Rs[5] = {series(spa::kR0, jme), series(spa::kR1, jme), series(spa::kR2, jme),
                        series(spa::kR3, jme), series(spa::kR4, jme)};
  const double L = wrap360(combine(Ls, 6, jme) / kDegToRad);
  const double B = combine(Bs, 2, jme) / kDegToRad;
  const double R = combine(Rs, 5, jme);

  // 3.3 Geocentric longitude Θ and latitude β.
  const double Theta = wrap360(L + 180.0);
  const double beta = -B;

  // 3.4 Nutation in longitude Δψ and obliquity Δε (deg).
  const double X[5] = {
      poly3(297.85036, 445267.111480, -0.0019142, 1.0 / 189474.0, jce),  // mean elongation moon–sun
      poly3(357.52772, 35999.050340, -0.0001603, -1.0 / 300000.0, jce),  // mean anomaly of the sun
      poly3(134.96298, 477198.867398, 0.0086972, 1.0 / 56250.0, jce),    // mean anomaly of the moon
      poly3(93.27191, 483202.017538, -0.0036825, 1.0 / 327270.0,
            jce),  // moon's argument of latitude
      poly3(125.04452, -1934.136261, 0.0020708, 1.0 / 450000.0, jce)};  // moon's ascending node
  double dpsi = 0, deps = 0;
  for (const auto& t : spa::kNutation) {
    double arg = 0;
    for (int j = 0; j < 5; ++j) arg += X[j] * t.Y[j];
    arg *= kDegToRad;
    dpsi += (t.a + t.b * jce) * std::sin(arg);
    deps += (t.c + t.d * jce) * std::cos(arg);
  }
  dpsi /= 36000000.0;
  deps /= 36000000.0;

  // 3.5 True obliquity of the ecliptic ε (deg), U = JME/10.
  const double U = jme / 10.0;
  static constexpr double kEps[11] = {84381.448, -4680.93, -1.55, 1999.25, -51.38, -249.67,
                                      -39.05,    7.12,     27.87, 5.79,    2.45};
  double eps0 = 0, p = 1;
  for (double c : kEps) eps0 += c * p, p *= U;
  const double eps = eps0 / 3600.0 + deps;

  // 3.6–3.7 Aberration Δτ and apparent sun longitude λ.
  const double dtau = -20.4898 / (3600.0 * R);
  const double lambda = Theta + dpsi + dtau;

  // 3.8 Apparent sidereal time at Greenwich ν (deg).
  const double nu0 = wrap360(280.46061837 + 360.98564736629 * (jd - 2451545.0) +
                             0.000387933 * jc * jc - jc * jc * jc / 38710000.0);
  const double nu = nu0 + dpsi * std::cos(eps * kDegToRad);

  // 3.9–3.10 Geocentric right ascension α and declination δ.
  const double lr = lambda * kDegToRad, er = eps * kDegToRad, br = beta * kDegToRad;
  const double alpha =
      wrap360(std::atan2(std::sin(lr) * std::cos(er) - std::tan(br) * std::sin(er), std::cos(lr)) /
              kDegToRad);
  const double delta =
      std::asin(std::sin(br) * std::cos(er) + std::cos(br) * std::sin(er) * std::sin(lr)) /
      kDegToRad;

  // 3.11 Observer local hour angle H.
  const double H = wrap360(nu + q.longitude_deg - alpha);

  // 3.12 Topocentric right ascension α′ and declination δ′ (parallax ξ).
  const double xi = 8.794 / (3600.0 * R) * kDegToRad;
  const double phi = q.latitude_deg * kDegToRad;
  const double u = std::atan(0.99664719 * std::tan(phi));
  const double x = std::cos(u) + q.elevation_m / 6378140.0 * std::cos(phi);
  const double y = 0.99664719 * std::sin(u) + q.elevation_m / 6378140.0 * std::sin(phi);
  const double Hr = H * kDegToRad, dr = delta * kDegToRad;
  const double dalpha =
      std::atan2(-x * std::sin(xi) * std::sin(Hr), std::cos(dr) - x * std::sin(xi) * std::cos(Hr));
  const double delta_p = std::atan2((std::sin(dr) - y * std::sin(xi)) * std::cos(dalpha),
                                    std::cos(dr) - x * std::sin(xi) * std::cos(Hr));
  const double Hp = Hr - dalpha;

  // 3.13 Topocentric elevation e0, refraction Δe, zenith θ.
  const double e0 = std::asin(std::sin(phi) * std::sin(delta_p) +
                              std::cos(phi) * std::cos(delta_p) * std::cos(Hp)) /
                    kDegToRad;
  double de = 0;
  if (e0 >= -(kSunRadiusDeg + kAtmosRefractionDeg))
    de = q.pressure_mbar / 1010.0 * 283.0 / (273.0 + q.temperature_c) * 1.02 /
         (60.0 * std::tan((e0 + 10.3 / (e0 + 5.11)) * kDegToRad));

  // 3.14–3.15 Topocentric astronomers' azimuth Γ (from south, westward) → Φ from north, eastward.
  const double Gamma =
      std::atan2(std::sin(Hp), std::cos(Hp) * std::sin(phi) - std::tan(delta_p) * std::cos(phi)) /
      kDegToRad;
  const double Phi = wrap360(Gamma + 180.0);

  SolarPosition out;
  out.zenith_rad = (90.0 - e0) * kDegToRad;
  out.apparent_zenith_rad = (90.0 - (e0 + de)) * kDegToRad;
  out.azimuth_rad = Phi * kDegToRad;
  if (out.azimuth_rad >= 2 * M_PI) out.azimuth_rad -= 2 * M_PI;
  return out;
}

}  // namespace aerial
