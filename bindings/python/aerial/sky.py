"""Preetham sky (SPEC §2, Eq. 6) queries and sky synthesis into images."""

import ctypes
from collections import namedtuple

import numpy as np

from . import _native as N
from .images import View

Direction = namedtuple("Direction", "zenith_rad azimuth_rad")


def as_direction(d, name="direction"):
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


def luminance_ratio(turbidity, sun, view, reference=(0.0, 0.0)):
    """Y(view)/Y(reference) = F(θ,γ)/F(θ_ref,γ_ref) (Eq. 6, 9)."""
    out = ctypes.c_double()
    N.call("aerial_sky_luminance_ratio", float(turbidity), as_direction(sun, "sun"),
           as_direction(view, "view"), as_direction(reference, "reference"), ctypes.byref(out))
    return out.value


def xyY(turbidity, sun, view):
    """Preetham sky colour: np.array([x, y, Y cd/m²])."""
    out = (ctypes.c_double * 3)()
    N.call("aerial_sky_xyY", float(turbidity), as_direction(sun, "sun"), as_direction(view, "view"),
           out)
    return np.array(out[:], dtype=np.float64)


def zenith_xyY(turbidity, sun_zenith_rad):
    """Zenith (x_z, y_z, Y_z cd/m²) for a sun zenith angle."""
    out = (ctypes.c_double * 3)()
    N.call("aerial_sky_zenith_xyY", float(turbidity), float(sun_zenith_rad), out)
    return np.array(out[:], dtype=np.float64)


def sky_render(width=None, height=None, *, turbidity=None, sun=None, exposure=None,
               projection=None, dtype=np.float32, channels=3, transfer=None, out=None,
               return_luminance_max=False):
    """Render a Preetham sky → numpy image (float32 linear, or uint8 sRGB for dtype=uint8).

    `out` (H×W×3|4, uint8 or float32) is rendered into in place when given. projection: a
    Projection (None: fisheye-equidistant of the image's size).
    """
    from .projection import as_projection
    desc = N.defaults(N.SkyRenderDesc_c, "aerial_sky_render_desc_defaults")
    if turbidity is not None:
        desc.turbidity = float(turbidity)
    if sun is not None:
        desc.sun = as_direction(sun, "sun")
    if exposure is not None:
        desc.exposure = float(exposure)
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
    v = View(out, "image", transfer=transfer, writable=True)
    lmax = ctypes.c_double()
    N.call("aerial_sky_render", ctypes.byref(desc), v.ref, ctypes.byref(lmax))
    return (out, lmax.value) if return_luminance_max else out
