"""Solar position (NREL SPA) from UTC time and place; ISO 8601 parsing; sun detection in a frame."""

from __future__ import annotations

import ctypes
import datetime as _dt
from typing import Any, NamedTuple, Optional, Tuple

import numpy as np
from numpy.typing import ArrayLike

from . import _native as N
from .images import TransferLike, View
from .projection import ProjectionLike, as_projection
from .sky import Direction

class SunPosition(NamedTuple):
    """The sun's zenith and azimuth (clockwise from north) and refraction-corrected zenith (rad)."""
    zenith_rad: float
    azimuth_rad: float
    apparent_zenith_rad: float


def parse_utc(text: str) -> float:
    """ISO 8601 UTC time ('2013-05-27T15:45:00Z') → seconds since the Unix epoch."""
    out = ctypes.c_double()
    N.call("aerial_utc_parse", N.encode(text, "text"), ctypes.byref(out))
    return out.value


def _unix_time(t: Any) -> float:
    if isinstance(t, str):
        return parse_utc(t)
    if isinstance(t, _dt.datetime):
        if t.tzinfo is None:
            t = t.replace(tzinfo=_dt.timezone.utc)
        return t.timestamp()
    if isinstance(t, np.datetime64):
        return (t - np.datetime64("1970-01-01T00:00:00")) / np.timedelta64(1, "ns") * 1e-9
    return float(t)


def sun_position(time: Any, latitude_deg: float, longitude_deg: float,
                 elevation_m: Optional[float] = None, *, pressure_mbar: Optional[float] = None,
                 temperature_c: Optional[float] = None,
                 delta_t_s: Optional[float] = None) -> SunPosition:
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


def sun_detect(sky: ArrayLike, projection: ProjectionLike = None,
               transfer: Optional[TransferLike] = None) -> Tuple[Direction, float]:
    """(Direction, confidence ∈ [0,1]) of the sun found in a sky frame."""
    v = View(sky, "sky", transfer=transfer)
    proj = as_projection(projection, width=v.c.width, height=v.c.height)
    d = N.Direction_c()
    conf = ctypes.c_double()
    N.call("aerial_sun_detect", v.ref, ctypes.byref(proj), ctypes.byref(d), ctypes.byref(conf))
    return Direction(d.zenith_rad, d.azimuth_rad), conf.value


__all__ = ["SunPosition", "parse_utc", "sun_detect", "sun_position"]
