"""Sky-frame projections: pixel ↔ sky direction (zenith from up, azimuth clockwise from north)."""

from __future__ import annotations

import ctypes
from typing import Any, Mapping, Optional, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike

from . import _native as N
from ._keywords import check_keywords
from .sky import Direction, as_direction


def projection_from_name(name: str) -> int:
    out = ctypes.c_int32()
    N.call("aerial_projection_kind_from_name", N.encode(name, "name"), ctypes.byref(out))
    return out.value


def projection_name(kind: int) -> Optional[str]:
    return N.decode(N.call_value("aerial_projection_kind_name", int(kind)))


class Projection:
    """aerial_projection. kind: name ('fisheye-equidistant', 'fisheye-equisolid',
    'equirectangular', 'kannala-brandt', 'fisheye-polynomial', 'pinhole') or enum value; None
    fields keep library defaults.

    camera_matrix (9, row-major K) and distortion (4: Kannala–Brandt k1..k4, pinhole k1, k2, p1,
    p2); rotation (9): camera→world. The fisheye kinds: center_offset_px (2: optical centre −
    image centre, x right, y down), radius_px (the image circle's radius; 0 = min(W, H)/2);
    radial_polynomial (6: c1..c6 of r/radius_px = Σ c_k θ^k, fisheye-polynomial). mirrored: True
    when the image is a map of the sky (east right of north) rather than the sky seen from below.
    """

    _FIELDS = ("kind", "width", "height", "fov_rad", "north_rad", "camera_matrix", "distortion",
               "rotation", "center_offset_px", "radius_px", "radial_polynomial", "mirrored")
    _ARRAYS = (("camera_matrix", 9), ("distortion", 4), ("rotation", 9), ("center_offset_px", 2),
               ("radial_polynomial", 6))

    def __init__(self, kind: Union[str, int, None] = None, width: Optional[int] = None,
                 height: Optional[int] = None, fov_rad: Optional[float] = None,
                 north_rad: Optional[float] = None, camera_matrix: Optional[ArrayLike] = None,
                 distortion: Optional[ArrayLike] = None,
                 rotation: Optional[ArrayLike] = None,
                 center_offset_px: Optional[ArrayLike] = None, radius_px: Optional[float] = None,
                 radial_polynomial: Optional[ArrayLike] = None,
                 mirrored: Optional[bool] = None) -> None:
        self.kind = kind
        self.width = width
        self.height = height
        self.fov_rad = fov_rad
        self.north_rad = north_rad
        self.camera_matrix = camera_matrix
        self.distortion = distortion
        self.rotation = rotation
        self.center_offset_px = center_offset_px
        self.radius_px = radius_px
        self.radial_polynomial = radial_polynomial
        self.mirrored = mirrored
        self._calibration_c = None

    def __repr__(self) -> str:
        return "Projection(%s)" % ", ".join("%s=%r" % (f, getattr(self, f)) for f in self._FIELDS
                                            if getattr(self, f) is not None)

    @classmethod
    def from_calibration(cls, path: Any, width: Optional[int] = None, height: Optional[int] = None,
                         **kw: Any) -> "Projection":
        """Kannala–Brandt K and D from an OpenCV YAML/JSON calibration file."""
        check_keywords("Projection.from_calibration", kw, cls._FIELDS, ("path",))
        p = cls(width=width, height=height, **kw)
        c = p.to_c()
        N.call("aerial_projection_load_calibration", ctypes.byref(c), N.encode(path, "path"))
        p.kind = c.kind
        p.camera_matrix = list(c.camera_matrix)
        p.distortion = list(c.distortion)
        return p

    def to_c(self) -> Any:
        c = N.defaults(N.Projection_c, "aerial_projection_defaults")
        if self.kind is not None:
            c.kind = projection_from_name(self.kind) if isinstance(self.kind, str) else int(self.kind)
        for f in ("width", "height"):
            if getattr(self, f) is not None:
                setattr(c, f, int(getattr(self, f)))
        for f in ("fov_rad", "north_rad", "radius_px"):
            if getattr(self, f) is not None:
                setattr(c, f, float(getattr(self, f)))
        if self.mirrored is not None:
            c.mirrored = int(self.mirrored)
        for f, n in self._ARRAYS:
            v = getattr(self, f)
            if v is not None:
                a = np.asarray(v, dtype=np.float64).reshape(-1)
                if a.shape[0] != n:
                    from .errors import InvalidArgumentError
                    raise InvalidArgumentError("%s: expected %d values, got %d" % (f, n, a.shape[0]))
                setattr(c, f, (ctypes.c_double * n)(*a))
        return c

    def pixel_to_direction(self, x: float, y: float) -> Optional[Direction]:
        """Direction at pixel (x, y) (centres at integer + 0.5), or None outside the domain."""
        c = self.to_c()
        d = N.Direction_c()
        valid = ctypes.c_int32()
        N.call("aerial_projection_pixel_to_direction", ctypes.byref(c), float(x), float(y),
               ctypes.byref(d), ctypes.byref(valid))
        return Direction(d.zenith_rad, d.azimuth_rad) if valid.value else None

    def direction_to_pixel(self, direction: Any) -> Optional[Tuple[float, float]]:
        """(x, y) where a direction lands, or None outside the image."""
        c = self.to_c()
        x, y = ctypes.c_double(), ctypes.c_double()
        valid = ctypes.c_int32()
        N.call("aerial_projection_direction_to_pixel", ctypes.byref(c),
               as_direction(direction), ctypes.byref(x), ctypes.byref(y), ctypes.byref(valid))
        return (x.value, y.value) if valid.value else None


ProjectionLike = Union[Projection, str, Mapping[str, Any], None]
"""A Projection, a kind name, a dict of Projection fields, or None (the default for the frame)."""


def as_projection(projection: Any = None, width: Optional[int] = None,
                  height: Optional[int] = None) -> Any:
    """A Projection_c from a Projection / kind name / dict, with the image size filled in."""
    if isinstance(projection, N.Projection_c):
        return projection
    if projection is None:
        p = Projection()
    elif isinstance(projection, Projection):
        p = projection
    elif isinstance(projection, str):
        p = Projection(kind=projection)
    elif isinstance(projection, dict):
        check_keywords("Projection", projection, Projection._FIELDS)
        p = Projection(**projection)
    else:
        raise TypeError("projection: expected a Projection, kind name, dict or None")
    c = p.to_c()
    if p.width is None and width is not None:
        c.width = int(width)
    if p.height is None and height is not None:
        c.height = int(height)
    return c


__all__ = ["Projection", "as_projection", "projection_from_name", "projection_name"]
