"""aerial_context: the spectral grid and the camera sensitivity; built-in camera list."""

from __future__ import annotations

import ctypes
import os
from typing import Any, List, NamedTuple, Optional

import numpy as np
from numpy.typing import ArrayLike

from . import _native as N
from ._handle import NativeHandle
from ._keywords import check_keywords
from .errors import BufferTooSmallError, InvalidArgumentError

_ATMOSPHERE_FIELDS = ("turbidity", "observer_height_m", "model")

class CameraInfo(NamedTuple):
    """A built-in camera: name, source of its curves and wavelength range (nm)."""
    name: str
    source: str
    wavelength_min_nm: float
    wavelength_max_nm: float


def cameras() -> List[CameraInfo]:
    """The built-in cameras as a list of CameraInfo."""
    n = ctypes.c_int32()
    N.call("aerial_camera_count", ctypes.byref(n))
    out = []
    for i in range(n.value):
        info = N.CameraInfo_c()
        info.struct_size = ctypes.sizeof(info)
        N.call("aerial_camera_describe", i, ctypes.byref(info))
        out.append(CameraInfo(N.decode(info.name.value), N.decode(info.source.value),
                              info.wavelength_min_nm, info.wavelength_max_nm))
    return out


def _looks_like_path(s):
    return isinstance(s, os.PathLike) or (isinstance(s, str) and (
        os.sep in s or s.lower().endswith(".csv") or os.path.isfile(s)))


class Context(NativeHandle):
    """A configured aerial_context. Use as a context manager, or call close().

    camera: None (the library default, "srgb"), a built-in name, a CSV path
    (wavelength_nm,r,g,b), a (wavelength_nm, rgb) pair, or an N×4 array [λ, r, g, b].
    A configured context is read-only during computation (safe to share across threads); the
    set_* methods change it and need external synchronisation.
    max_image_pixels bounds the size a file may declare for images loaded through this context
    (image_load(path, context=ctx), Video(source, context=ctx)); None or 0 is the default,
    DEFAULT_MAX_IMAGE_PIXELS = 2**27; at most 2**32.
    """

    _destroy = "aerial_context_destroy"
    _label = "context"

    def __init__(self, camera: Any = None, wavelength_step_nm: Optional[float] = None,
                 thread_count: Optional[int] = None,
                 max_image_pixels: Optional[int] = None) -> None:
        opts = N.defaults(N.ContextOptions_c, "aerial_context_options_defaults")
        if max_image_pixels is not None:
            opts.max_image_pixels = int(max_image_pixels)
        if wavelength_step_nm is not None:
            opts.wavelength_step_nm = float(wavelength_step_nm)
        if thread_count is not None:
            opts.thread_count = int(thread_count)
        handle = ctypes.c_void_p()
        N.call("aerial_context_create", ctypes.byref(opts), ctypes.byref(handle))
        self._handle = handle
        self.wavelength_step_nm = opts.wavelength_step_nm
        try:
            if camera is not None:
                self.camera = camera
        except BaseException:
            self.close()
            raise

    @property
    def max_image_pixels(self) -> int:
        """The pixel limit of images loaded through this context (the default resolved)."""
        n = ctypes.c_int64()
        N.call("aerial_context_max_image_pixels", self.handle, ctypes.byref(n))
        return n.value

    # camera -------------------------------------------------------------------------------------
    def set_camera(self, name: str) -> None:
        """Select a built-in camera sensitivity by name."""
        N.call("aerial_context_set_camera", self.handle, N.encode(name, "name"))

    def set_camera_sensitivity(self, wavelength_nm: ArrayLike, rgb: ArrayLike,
                               label: Optional[str] = None) -> None:
        """Caller sensitivities: wavelength_nm (N,), rgb (N, 3)."""
        wl = np.ascontiguousarray(wavelength_nm, dtype=np.float64)
        q = np.ascontiguousarray(rgb, dtype=np.float64)
        if wl.ndim != 1 or q.shape != (wl.shape[0], 3):
            raise InvalidArgumentError("rgb: shape %s does not match wavelength_nm %s (need N×3)"
                                       % (q.shape, wl.shape))
        N.call("aerial_context_set_camera_sensitivity", self.handle,
               wl.ctypes.data_as(N.c_double_p), q.ctypes.data_as(N.c_double_p),
               int(wl.shape[0]), N.encode(label, "label"))

    def load_camera_csv(self, path: Any) -> None:
        """Sensitivities from a CSV file (header wavelength_nm,r,g,b; '#' comments)."""
        N.call("aerial_context_load_camera_csv", self.handle, N.encode(path, "path"))

    @property
    def camera(self) -> Optional[str]:
        """Name of the context's camera (built-in name, label or CSV path)."""
        cap = 256
        while True:
            buf = ctypes.create_string_buffer(cap)
            try:
                N.call("aerial_context_camera_name", self.handle, buf, cap)
                return N.decode(buf.value)
            except BufferTooSmallError:
                if cap >= (1 << 20):
                    raise
                cap *= 4

    @camera.setter
    def camera(self, camera: Any) -> None:
        if isinstance(camera, np.ndarray) and camera.ndim == 2 and camera.shape[1] == 4:
            self.set_camera_sensitivity(camera[:, 0], camera[:, 1:4])
        elif isinstance(camera, (tuple, list)) and len(camera) in (2, 3) \
                and not isinstance(camera[0], str):
            self.set_camera_sensitivity(*camera)
        elif _looks_like_path(camera):
            self.load_camera_csv(camera)
        else:
            self.set_camera(camera)

    # compute (thin forwards to the module functions) -------------------------------------------
    def attenuation(self, distances_m: ArrayLike, atmosphere: Any = None,
                    elevation_rad: float = 0.0, **kw: Any) -> np.ndarray:
        """attenuation(..., context=self)."""
        from .attenuation import attenuation
        check_keywords("Context.attenuation", kw, _ATMOSPHERE_FIELDS,
                       ("distances_m", "atmosphere", "elevation_rad"))
        return attenuation(distances_m, atmosphere, elevation_rad=elevation_rad, context=self, **kw)

    def attenuation_reference(self, distances_m: ArrayLike, atmosphere: Any = None,
                              elevation_rad: float = 0.0, **kw: Any) -> np.ndarray:
        """attenuation_reference(..., context=self)."""
        from .attenuation import attenuation_reference
        check_keywords("Context.attenuation_reference", kw, _ATMOSPHERE_FIELDS,
                       ("distances_m", "atmosphere", "elevation_rad"))
        return attenuation_reference(distances_m, atmosphere, elevation_rad=elevation_rad,
                                     context=self, **kw)

    def lut(self, desc: Any = None, atmosphere: Any = None, **kw: Any) -> np.ndarray:
        """lut(..., context=self)."""
        from .attenuation import LutDesc, lut
        check_keywords("Context.lut", kw, LutDesc._FIELDS + ("half", "out") + _ATMOSPHERE_FIELDS,
                       ("desc", "atmosphere"))
        return lut(desc, atmosphere, context=self, **kw)


class _BorrowedOrTemporary:
    """`with context_for(ctx, camera) as c:` — ctx itself, or a temporary default context."""

    def __init__(self, context: Optional["Context"], camera: Any = None) -> None:
        self._given = context
        self._camera = camera
        self._own = None

    def __enter__(self) -> "Context":
        if self._given is not None:
            if self._camera is not None:
                raise InvalidArgumentError("camera: give it to the Context, not with context=")
            return self._given
        self._own = Context(camera=self._camera)
        return self._own

    def __exit__(self, *exc):
        if self._own is not None:
            self._own.close()
        return False


def context_for(context: Optional[Context] = None, camera: Any = None) -> _BorrowedOrTemporary:
    return _BorrowedOrTemporary(context, camera)


__all__ = ["CameraInfo", "Context", "cameras", "context_for"]
