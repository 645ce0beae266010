"""Solar position against pvlib's implementation of NREL SPA (Reda & Andreas 2008).

Hundreds of random UTC times 1950–2050 and places over the whole globe; the zenith without
refraction, the azimuth and the apparent (refracted) zenith must agree within 0.01° (docs/conventions.md "Tolerances":
"SPA-grade, ≤ 0.01° against NREL SPA"). Pressure, temperature and ΔT are passed to both sides.
"""

import math

import numpy as np
import pandas as pd
import pytest

import aerial
from support import requires

# pvlib is a test requirement (bindings/run_tests.sh installs it): a missing pvlib is an error,
# not a skip, so the SPA comparison cannot silently disappear.
import pvlib.solarposition as pvlib_solarposition  # noqa: E402

TOLERANCE_DEG = 0.01  # docs/conventions.md "Tolerances"
SAMPLES = 400
T0 = pd.Timestamp("1950-01-01T00:00:00Z").timestamp()
T1 = pd.Timestamp("2051-01-01T00:00:00Z").timestamp()


def _pvlib(unix_s, lat, lon, elevation_m, pressure_mbar, temperature_c, delta_t_s):
    t = pd.DatetimeIndex([pd.Timestamp(unix_s, unit="s", tz="UTC")])
    r = pvlib_solarposition.spa_python(t, lat, lon, altitude=elevation_m,
                                       pressure=pressure_mbar * 100.0, temperature=temperature_c,
                                       delta_t=delta_t_s, how="numpy")
    return (float(r["zenith"].iloc[0]), float(r["azimuth"].iloc[0]),
            float(r["apparent_zenith"].iloc[0]))


def _angle_diff_deg(a, b):
    return abs((a - b + 180.0) % 360.0 - 180.0)


def _random_cases(seed):
    rng = np.random.default_rng(seed)
    for _ in range(SAMPLES):
        yield dict(
            unix_s=float(rng.uniform(T0, T1)),
            lat=float(np.degrees(np.arcsin(rng.uniform(-1.0, 1.0)))),  # uniform over the sphere
            lon=float(rng.uniform(-180.0, 180.0)),
            elevation_m=float(rng.uniform(0.0, 4000.0)),
            pressure_mbar=float(rng.uniform(600.0, 1050.0)),
            temperature_c=float(rng.uniform(-30.0, 40.0)),
            delta_t_s=float(rng.uniform(29.0, 90.0)),  # ΔT spans ≈ 29 s (1950) to ≈ 70+ s (2020s)
        )


@requires("aerial_sun_query_defaults", "aerial_sun_position_compute")
def test_sun_position_matches_pvlib_spa():
    worst = {"zenith": (0.0, None), "azimuth": (0.0, None), "apparent_zenith": (0.0, None)}
    for case in _random_cases(20260527):
        got = aerial.sun_position(case["unix_s"], case["lat"], case["lon"], case["elevation_m"],
                                  pressure_mbar=case["pressure_mbar"],
                                  temperature_c=case["temperature_c"], delta_t_s=case["delta_t_s"])
        zen, azi, app = _pvlib(**case)
        errs = {"zenith": abs(math.degrees(got.zenith_rad) - zen),
                "apparent_zenith": abs(math.degrees(got.apparent_zenith_rad) - app)}
        # Azimuth is undefined with the sun at the zenith; 0.01° of zenith error moves it by up to
        # 0.01°/sin θ, so compare it only where θ > 1°.
        if zen > 1.0:
            errs["azimuth"] = _angle_diff_deg(math.degrees(got.azimuth_rad), azi)
        for k, e in errs.items():
            if e > worst[k][0]:
                worst[k] = (e, dict(case, pvlib=(zen, azi, app),
                                    aerial=tuple(math.degrees(v) for v in got)))
    for k, (e, where) in worst.items():
        assert e <= TOLERANCE_DEG, "%s differs by %.4g° at %s" % (k, e, where)


@requires("aerial_sun_query_defaults", "aerial_sun_position_compute")
def test_sun_query_defaults_are_documented_values():
    # aerial.h: pressure 1013.25 mbar, 12 °C, ΔT 69 s, elevation 0. Run with the library defaults
    # and pvlib given those values explicitly.
    for case in list(_random_cases(7))[:40]:
        got = aerial.sun_position(case["unix_s"], case["lat"], case["lon"])
        zen, azi, app = _pvlib(case["unix_s"], case["lat"], case["lon"], 0.0, 1013.25, 12.0, 69.0)
        assert abs(math.degrees(got.zenith_rad) - zen) <= TOLERANCE_DEG
        assert abs(math.degrees(got.apparent_zenith_rad) - app) <= TOLERANCE_DEG


@requires("aerial_utc_parse", "aerial_sun_query_defaults", "aerial_sun_position_compute")
def test_iso_time_and_paper_example():
    # The paper's capture: 2013-05-27 15:45 UTC; a place in Tokyo.
    t = aerial.parse_utc("2013-05-27T15:45:00Z")
    assert t == pd.Timestamp("2013-05-27T15:45:00Z").timestamp()
    got = aerial.sun_position("2013-05-27T15:45:00Z", 35.66, 139.68, 40.0)
    zen, azi, app = _pvlib(t, 35.66, 139.68, 40.0, 1013.25, 12.0, 69.0)
    assert abs(math.degrees(got.zenith_rad) - zen) <= TOLERANCE_DEG
    assert _angle_diff_deg(math.degrees(got.azimuth_rad), azi) <= TOLERANCE_DEG


@requires("aerial_sun_query_defaults", "aerial_sun_position_compute")
def test_sun_position_bad_input():
    # A latitude of 91° is finite but outside [-90, 90]: either status is a fair reading of aerial.h.
    bad_range = (aerial.InvalidArgumentError, aerial.OutOfDomainError)
    with pytest.raises(bad_range, match="(?i)latitude"):
        aerial.sun_position(0.0, 91.0, 0.0)
    with pytest.raises(bad_range, match="(?i)longitude"):
        aerial.sun_position(0.0, 10.0, 181.0)
    with pytest.raises(aerial.InvalidArgumentError, match="(?i)time"):
        aerial.sun_position(float("nan"), 10.0, 0.0)
