"""Solar position (NREL SPA) from UTC time and place; ISO 8601 parsing; sun detection in a frame."""

import ctypes
import datetime as _dt
from collections import namedtuple

import numpy as np

from . import _native as N
from .images import View
from .projection import as_projection
from .sky import Direction

SunPosition = namedtuple("SunPosition", "zenith_rad azimuth_rad apparent_zenith_rad")


def parse_utc(text):
    """ISO 8601 UTC time ('2013-05-27T15:45:00Z') → seconds since the Unix epoch."""
    out = ctypes.c_double()
    N.call("aerial_parse_utc", N.encode(text, "text"), ctypes.byref(out))
    return out.value


def _unix_time(t):
    if isinstance(t, str):
        return parse_utc(t)
    if isinstance(t, _dt.datetime):
        if t.tzinfo is None:
            t = t.replace(tzinfo=_dt.timezone.utc)
        return t.timestamp()
    if isinstance(t, np.datetime64):
        return (t - np.datetime64("1970-01-01T00:00:00")) / np.timedelta64(1, "ns") * 1e-9
    return float(t)


def sun_position(time, latitude_deg, longitude_deg, elevation_m=None, *, pressure_mbar=None,
                 temperature_c=None, delta_t_s=None):
    """SunPosition(zenith_rad, azimuth_rad, apparent_zenith_rad) for a UTC time.

    time: Unix seconds, an ISO 8601 string, a datetime (naive = UTC) or numpy datetime64.
    None fields keep aerial_sun_query_defaults() (pressure 1013.25 mbar, 12 °C, ΔT 69 s).
    """
    q = N.defaults(N.SunQuery_c, "aerial_sun_query_defaults")
    q.unix_time_s = _unix_time(time)
    q.latitude_deg = float(latitude_deg)
    q.longitude_deg = float(longitude_deg)
    for name, v in (("elevation_m", elevation_m), ("pressure_mbar", pressure_mbar),
                    ("temperature_c", temperature_c), ("delta_t_s", delta_t_s)):
        if v is not None:
            setattr(q, name, float(v))
    p = N.SunPosition_c()
    p.struct_size = ctypes.sizeof(N.SunPosition_c)
    N.call("aerial_sun_position_compute", ctypes.byref(q), ctypes.byref(p))
    return SunPosition(p.zenith_rad, p.azimuth_rad, p.apparent_zenith_rad)


def sun_detect(sky, projection=None, transfer=None):
    """(Direction, confidence ∈ [0,1]) of the sun found in a sky frame."""
    v = View(sky, "sky", transfer=transfer)
    proj = as_projection(projection, width=v.c.width, height=v.c.height)
    d = N.Direction_c()
    conf = ctypes.c_double()
    N.call("aerial_sun_detect", v.ref, ctypes.byref(proj), ctypes.byref(d), ctypes.byref(conf))
    return Direction(d.zenith_rad, d.azimuth_rad), conf.value
