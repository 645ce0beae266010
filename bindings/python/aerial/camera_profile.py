"""Camera profiles (docs/camera_profile.md): a camera's response, black and saturation levels,
vignetting, geometry and exposure, read from a versioned JSON file.

    profile = aerial.CameraProfile.load("camera.json")
    r = aerial.estimate_turbidity(frame, sun, camera_profile=profile)  # projection: the profile's

Estimation linearises each sampled pixel through the profile (estimate_turbidity, Tracker and
Tracker.update take camera_profile= a CameraProfile or a path). A profile is immutable: one object
may be used from several threads.
"""

from __future__ import annotations

import ctypes
import os
from dataclasses import dataclass
from typing import Any, Optional, Tuple, Union

import numpy as np

from . import _native as N
from ._handle import NativeHandle
from .images import View
from .projection import Projection

_RESPONSE_KINDS = {N.RESPONSE_KIND_LINEAR: "linear", N.RESPONSE_KIND_SRGB: "srgb",
                   N.RESPONSE_KIND_GAMMA: "gamma", N.RESPONSE_KIND_TABLE: "table"}


@dataclass(frozen=True)
class Vignetting:
    """observed = true · (1 + a2 ρ² + a4 ρ⁴ + a6 ρ⁶), ρ = distance from center_px / radius_px."""
    center_px: Tuple[float, float]
    radius_px: float
    coefficients: Tuple[float, float, float]


class CameraProfile(NativeHandle):
    """aerial_camera_profile: load(path) or from_json(text); raises ParseError naming the file and
    the key for a malformed file, AerialIOError when it cannot be read."""

    _destroy = "aerial_camera_profile_destroy"
    _label = "camera profile"

    def __init__(self, handle: Any) -> None:
        self._handle = handle
        info = N.CameraProfileInfo_c()
        info.struct_size = ctypes.sizeof(info)
        N.call("aerial_camera_profile_describe", handle, ctypes.byref(info))
        self.version = info.version
        self.response_kind: Optional[str] = (_RESPONSE_KINDS[info.response_kind]
                                             if info.has_response else None)
        self.response_exponent = info.response_exponent
        n = info.response_table_count
        # the tables are copied: the arrays stay valid after close()
        self.response_table: Optional[np.ndarray] = (
            np.array([np.ctypeslib.as_array(t, shape=(n,)) for t in
                      (info.response_table_red, info.response_table_green,
                       info.response_table_blue)])
            if n > 0 else None)
        self.black_level = info.black_level
        self.saturation_level = info.saturation_level
        self.has_saturation_level = bool(info.has_saturation_level)
        self.vignetting: Optional[Vignetting] = (
            Vignetting(tuple(info.vignetting_center_px), info.vignetting_radius_px,
                       tuple(info.vignetting_coefficients)) if info.has_vignetting else None)
        self.has_geometry = bool(info.has_geometry)
        self.exposure = ({"time_s": info.exposure_time_s, "iso": info.exposure_iso,
                          "f_number": info.exposure_f_number} if info.has_exposure else None)
        self.name = self._text("aerial_camera_profile_name")
        self.sensitivity = self._text("aerial_camera_profile_sensitivity") or None

    @classmethod
    def load(cls, path: Union[str, os.PathLike]) -> "CameraProfile":
        h = ctypes.c_void_p()
        N.call("aerial_camera_profile_load", None, N.encode(path, "path"), ctypes.byref(h))
        return cls(h)

    @classmethod
    def from_json(cls, text: Union[str, bytes]) -> "CameraProfile":
        data = text.encode("utf-8") if isinstance(text, str) else bytes(text)
        h = ctypes.c_void_p()
        N.call("aerial_camera_profile_from_json", data, len(data), ctypes.byref(h))
        return cls(h)

    def _text(self, fn: str) -> str:
        buf = ctypes.create_string_buffer(4096)
        N.call(fn, self.handle, buf, len(buf))
        return N.decode(buf.value)

    def projection_c(self) -> Any:
        """The geometry as an aerial_projection (NoDataError when the profile has none)."""
        c = N.defaults(N.Projection_c, "aerial_projection_defaults")
        N.call("aerial_camera_profile_projection", self.handle, ctypes.byref(c))
        return c

    def projection(self) -> Projection:
        """The geometry as a Projection (NoDataError when the profile has none)."""
        c = self.projection_c()
        return Projection(kind=c.kind, width=c.width, height=c.height, fov_rad=c.fov_rad,
                          north_rad=c.north_rad, camera_matrix=list(c.camera_matrix),
                          distortion=list(c.distortion), rotation=list(c.rotation),
                          center_offset_px=list(c.center_offset_px), radius_px=c.radius_px,
                          radial_polynomial=list(c.radial_polynomial), mirrored=bool(c.mirrored))

    def linear_rgb(self, frame: Any, x: int, y: int) -> Tuple[np.ndarray, bool]:
        """Pixel (x, y) of frame linearised as estimation does: (rgb, clipped)."""
        v = View(frame, "frame")
        rgb = (ctypes.c_double * 3)()
        clipped = ctypes.c_int32()
        N.call("aerial_camera_profile_linear_rgb", self.handle, v.ref, int(x), int(y), rgb,
               ctypes.byref(clipped))
        return np.array(rgb[:]), bool(clipped.value)


CameraProfileLike = Union[CameraProfile, str, os.PathLike, None]
"""A CameraProfile, a path to a profile file, or None."""


def as_camera_profile(profile: CameraProfileLike) -> Optional[CameraProfile]:
    """A CameraProfile from a CameraProfile or a path (loaded); None stays None."""
    if profile is None or isinstance(profile, CameraProfile):
        return profile
    return CameraProfile.load(profile)
