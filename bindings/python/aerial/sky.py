"""Sky models — Preetham (docs/equations.md §2, Eq. 6) and Hosek–Wilkie 2012 (docs/equations.md §6) — queries and sky
synthesis into images."""

from __future__ import annotations

import ctypes
from typing import Any, NamedTuple, Optional, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike, DTypeLike

from . import _native as N
from .errors import NotFoundError
from .images import View, output_array

class Direction(NamedTuple):
    """A sky direction: zenith angle from up and azimuth clockwise from north (radians)."""
    zenith_rad: float
    azimuth_rad: float


DirectionLike = Union[Direction, Tuple[float, float], Any]
"""A Direction, a (zenith_rad, azimuth_rad) pair, or an object with those two fields."""


def as_direction(d: Any, name: str = "direction") -> Any:
    """A Direction_c from a Direction / (zenith_rad, azimuth_rad) pair / object with the fields."""
    if isinstance(d, N.Direction_c):
        return d
    if hasattr(d, "zenith_rad") and hasattr(d, "azimuth_rad"):
        return N.Direction_c(float(d.zenith_rad), float(d.azimuth_rad))
    try:
        z, a = d
    except (TypeError, ValueError):
        raise TypeError("%s: expected (zenith_rad, azimuth_rad), got %r" % (name, d)) from None
    return N.Direction_c(float(z), float(a))


SKY_MODELS = ("preetham", "hosek-wilkie")  # index = aerial_sky_model value


def sky_model_name(sky_model: int) -> Optional[str]:
    """aerial_sky_model_name(): 'preetham' | 'hosek-wilkie', None for an unknown value."""
    return N.decode(N.call_value("aerial_sky_model_name", int(sky_model)))


def sky_model_from(sky_model: Union[str, int], name: str = "sky_model") -> int:
    """The aerial_sky_model value of 'preetham' | 'hosek-wilkie' (any case, '_' or '-'), or of an
    int (passed on as is: the library checks it). Unknown names raise NotFoundError."""
    if isinstance(sky_model, str):
        key = sky_model.strip().lower().replace("_", "-").replace(" ", "-")
        if key == "hosekwilkie":
            key = "hosek-wilkie"
        if key in SKY_MODELS:
            return SKY_MODELS.index(key)
        raise NotFoundError("%s = %r: expected 'preetham' or 'hosek-wilkie'" % (name, sky_model))
    if isinstance(sky_model, (bool, float)) or not hasattr(sky_model, "__index__"):
        raise TypeError("%s: expected 'preetham', 'hosek-wilkie' or an aerial_sky_model int, got %r"
                        % (name, sky_model))
    return int(sky_model)


def hosek_wilkie_xyz(turbidity: ArrayLike, ground_albedo: ArrayLike, sun_elevation_rad: ArrayLike,
                     view_zenith_rad: ArrayLike, gamma_rad: ArrayLike) -> np.ndarray:
    """Hosek–Wilkie 2012 radiance F·L_M of the X, Y, Z channels (Y·683 is cd/m²) at view zenith θ
    and angle γ to the sun, for a sun elevation η (aerial_sky_hosek_wilkie_xyz, docs/equations.md §6).

    Every argument may be an array: they are broadcast together and the result has the broadcast
    shape + (3,) (np.array of 3 for scalars). Outside the domain (T ∈ [1, 10], albedo ∈ [0, 1],
    η ∈ [0, π/2], θ ∈ [0, π/2]) the library's OutOfDomainError names the argument.
    """
    args = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in
                                 (turbidity, ground_albedo, sun_elevation_rad, view_zenith_rad,
                                  gamma_rad)))
    shape = args[0].shape
    flat = [a.reshape(-1) for a in args]
    out = np.empty((flat[0].shape[0], 3), dtype=np.float64)
    buf = (ctypes.c_double * 3)()
    fn = "aerial_sky_hosek_wilkie_xyz"
    for i in range(out.shape[0]):
        N.call(fn, flat[0][i], flat[1][i], flat[2][i], flat[3][i], flat[4][i], buf)
        out[i] = buf[:]
    return out.reshape(shape + (3,))


def attenuation_turbidity_of_hosek_wilkie(turbidity: float, ground_albedo: float,
                                          sun_zenith_rad: float) -> float:
    """The Preetham T whose luminance distribution best matches a Hosek–Wilkie sky of turbidity T,
    ground albedo and sun zenith: the T that drives Γ, LUTs and apply (an estimate's
    attenuation_turbidity for sky_model='hosek-wilkie')."""
    out = ctypes.c_double()
    N.call("aerial_attenuation_turbidity_from_hosek_wilkie", float(turbidity), float(ground_albedo),
           float(sun_zenith_rad), ctypes.byref(out))
    return out.value


def luminance_ratio(turbidity: float, sun: DirectionLike, view: DirectionLike,
                    reference: DirectionLike = (0.0, 0.0)) -> float:
    """Y(view)/Y(reference) = F(θ,γ)/F(θ_ref,γ_ref) (Eq. 6, 9)."""
    out = ctypes.c_double()
    N.call("aerial_sky_luminance_ratio", float(turbidity), as_direction(sun, "sun"),
           as_direction(view, "view"), as_direction(reference, "reference"), ctypes.byref(out))
    return out.value


def xyY(turbidity: float, sun: DirectionLike, view: DirectionLike) -> np.ndarray:
    """Preetham sky colour: np.array([x, y, Y cd/m²])."""
    out = (ctypes.c_double * 3)()
    N.call("aerial_sky_xyY", float(turbidity), as_direction(sun, "sun"), as_direction(view, "view"),
           out)
    return np.array(out[:], dtype=np.float64)


def zenith_xyY(turbidity: float, sun_zenith_rad: float) -> np.ndarray:
    """Zenith (x_z, y_z, Y_z cd/m²) for a sun zenith angle."""
    out = (ctypes.c_double * 3)()
    N.call("aerial_sky_zenith_xyY", float(turbidity), float(sun_zenith_rad), out)
    return np.array(out[:], dtype=np.float64)


def sky_render(width: Optional[int] = None, height: Optional[int] = None, *,
               turbidity: Optional[float] = None, sun: Optional[DirectionLike] = None,
               exposure: Optional[float] = None, projection: Any = None,
               sky_model: Union[str, int, None] = None, ground_albedo: Optional[float] = None,
               dtype: DTypeLike = np.float32, channels: int = 3,
               transfer: Union[str, int, None] = None, out: Optional[np.ndarray] = None,
               return_luminance_max: bool = False) -> Union[np.ndarray, Tuple[np.ndarray, float]]:
    """Render a sky → numpy image (float32 linear, or uint8 sRGB for dtype=uint8).

    sky_model: 'preetham' (default) | 'hosek-wilkie' (or the aerial_sky_model int); ground_albedo
    ∈ [0, 1] for Hosek–Wilkie (default 0.2). `out` (H×W×3|4, uint8 or float32) is rendered into in
    place when given. projection: a Projection (None: fisheye-equidistant of the image's size).
    """
    from .projection import as_projection
    desc = N.defaults(N.SkyRenderDesc_c, "aerial_sky_render_desc_defaults")
    if sky_model is not None:
        desc.sky_model = sky_model_from(sky_model)
    if ground_albedo is not None:
        desc.ground_albedo = float(ground_albedo)
    if turbidity is not None:
        desc.turbidity = float(turbidity)
    if sun is not None:
        desc.sun = as_direction(sun, "sun")
    if exposure is not None:
        desc.exposure = float(exposure)
    if out is not None:
        output_array(out, "out")
    if out is None:
        if projection is not None and (width is None or height is None):
            p = as_projection(projection)
            width, height = p.width, p.height
        if width is None or height is None:
            raise TypeError("sky_render: give width and height, a projection, or out=")
        out = np.zeros((int(height), int(width), int(channels)), dtype=dtype)
    proj_c = as_projection(projection, width=out.shape[1], height=out.shape[0]) \
        if projection is not None else None
    if proj_c is not None:
        desc.projection = ctypes.pointer(proj_c)
    v = View(out, "out", transfer=transfer, writable=True)
    lmax = ctypes.c_double()
    N.call("aerial_sky_render", ctypes.byref(desc), v.ref, ctypes.byref(lmax))
    return (out, lmax.value) if return_luminance_max else out


__all__ = ["SKY_MODELS", "Direction", "as_direction", "attenuation_turbidity_of_hosek_wilkie",
           "hosek_wilkie_xyz", "luminance_ratio", "sky_model_from", "sky_model_name", "sky_render",
           "xyY", "zenith_xyY"]
