"""Attenuation Γ_c(s) (Eq. 17) and the LUT textures the shaders sample."""

from __future__ import annotations

import ctypes
from typing import Any, Dict, Mapping, Optional, Tuple, Union

import numpy as np

from . import _native as N
from .atmosphere import AtmosphereLike, as_atmosphere
from ._keywords import unknown_keyword
from .context import Context, context_for
from .errors import BufferTooSmallError, InvalidArgumentError
from ._keywords import check_keywords
from ._types import ArrayLike, PathLike
from .images import output_array

_ATMOSPHERE_FIELDS = ("turbidity", "observer_height_m", "model")


def _distances(distances_m):
    if distances_m is None:
        return None
    d = np.ascontiguousarray(distances_m, dtype=np.float64)
    return d


def _gamma(fn, distances_m, atmosphere, elevation_rad, context, camera, kw):
    atm = as_atmosphere(atmosphere, **kw).to_c()
    d = _distances(distances_m)
    shape = () if d is None else d.shape
    flat = None if d is None else d.reshape(-1)
    count = 1 if flat is None else flat.shape[0]
    out = np.empty((max(count, 1), 3), dtype=np.float64)
    with context_for(context, camera) as ctx:
        # distances None → NULL: the library reports the argument (kept for error tests).
        N.call(fn, ctx.handle, ctypes.byref(atm), float(elevation_rad),
               None if flat is None else flat.ctypes.data_as(N.c_double_p), count,
               out.ctypes.data_as(N.c_double_p))
    return out[:count].reshape(shape + (3,))


def attenuation(distances_m: ArrayLike, atmosphere: AtmosphereLike = None, *,
                elevation_rad: float = 0.0, context: Optional[Context] = None, camera: Any = None,
                **atmosphere_fields: Any) -> np.ndarray:
    """Γ_c(s) for distances (m; any shape) → array of shape distances.shape + (3,).

    atmosphere: Atmosphere | dict | turbidity number | None; atmosphere_fields (turbidity=,
    observer_height_m=, model=) override it. context: a Context (else a temporary one with
    `camera`). Uses the context's wavelength grid (fast path).
    """
    check_keywords("attenuation", atmosphere_fields, _ATMOSPHERE_FIELDS,
                   ("distances_m", "atmosphere", "elevation_rad", "context", "camera"))
    return _gamma("aerial_attenuation_compute", distances_m, atmosphere, elevation_rad, context, camera,
                  atmosphere_fields)


def attenuation_reference(distances_m: ArrayLike, atmosphere: AtmosphereLike = None, *,
                          elevation_rad: float = 0.0, context: Optional[Context] = None,
                          camera: Any = None, **atmosphere_fields: Any) -> np.ndarray:
    """As attenuation(), through the library's 1 nm double-precision reference path."""
    check_keywords("attenuation_reference", atmosphere_fields, _ATMOSPHERE_FIELDS,
                   ("distances_m", "atmosphere", "elevation_rad", "context", "camera"))
    return _gamma("aerial_attenuation_compute_reference", distances_m, atmosphere, elevation_rad, context,
                  camera, atmosphere_fields)


# ------------------------------------------------------------------------------------------------
# LUTs
# ------------------------------------------------------------------------------------------------
_LAYOUT_NAMES = {"distance": N.LUT_LAYOUT_DISTANCE, "distance-turbidity": N.LUT_LAYOUT_DISTANCE_TURBIDITY,
                 "distance-elevation": N.LUT_LAYOUT_DISTANCE_ELEVATION}


def lut_layout_from_name(name: str) -> int:
    out = ctypes.c_int32()
    N.call("aerial_lut_layout_from_name", N.encode(name, "name"), ctypes.byref(out))
    return out.value


def lut_layout_name(layout: int) -> Optional[str]:
    return N.decode(N.call_value("aerial_lut_layout_name", int(layout)))


class LutDesc:
    """aerial_lut_desc: layout, width, height, texel_format ('rgba32f' | 'rgba16f' or half=True),
    max_distance_m, turbidity_min/max, elevation_min_rad/max_rad, row_order ('top-down', the
    default: buffer row 0 = T_min or elevation min; 'bottom-up': for loaders that put scanline 0 at
    the bottom, e.g. three.js's EXRLoader). None = library default."""

    _FIELDS = ("layout", "width", "height", "texel_format", "max_distance_m", "turbidity_min",
               "turbidity_max", "elevation_min_rad", "elevation_max_rad", "row_order")

    def __init__(self, layout: Union[str, int, None] = None, width: Optional[int] = None,
                 height: Optional[int] = None, texel_format: Union[str, int, None] = None,
                 max_distance_m: Optional[float] = None, turbidity_min: Optional[float] = None,
                 turbidity_max: Optional[float] = None,
                 elevation_min_rad: Optional[float] = None,
                 elevation_max_rad: Optional[float] = None, half: Optional[bool] = None,
                 row_order: Union[str, int, None] = None) -> None:
        self.layout = layout
        self.width = width
        self.height = height
        self.texel_format = texel_format
        if half is not None:
            self.texel_format = N.TEXEL_FORMAT_RGBA16F if half else N.TEXEL_FORMAT_RGBA32F
        self.max_distance_m = max_distance_m
        self.turbidity_min = turbidity_min
        self.turbidity_max = turbidity_max
        self.elevation_min_rad = elevation_min_rad
        self.elevation_max_rad = elevation_max_rad
        self.row_order = row_order

    def __repr__(self) -> str:
        return "LutDesc(%s)" % ", ".join("%s=%r" % (f, getattr(self, f)) for f in self._FIELDS)

    def to_c(self) -> Any:
        c = N.defaults(N.LutDesc_c, "aerial_lut_desc_defaults")
        for f in self._FIELDS:
            v = getattr(self, f)
            if v is None:
                continue
            if f == "layout" and isinstance(v, str):
                v = lut_layout_from_name(v)
            elif f == "texel_format" and isinstance(v, str):
                try:
                    v = {"rgba32f": N.TEXEL_FORMAT_RGBA32F, "rgba16f": N.TEXEL_FORMAT_RGBA16F,
                         "float": N.TEXEL_FORMAT_RGBA32F, "half": N.TEXEL_FORMAT_RGBA16F}[v.lower()]
                except KeyError:
                    raise InvalidArgumentError("texel_format = %r: expected 'rgba32f' or 'rgba16f'"
                                               % v) from None
            elif f == "row_order" and isinstance(v, str):
                try:
                    v = {"top-down": 0, "bottom-up": 1}[v.lower()]
                except KeyError:
                    raise InvalidArgumentError("row_order = %r: expected 'top-down' or 'bottom-up'"
                                               % v) from None
            setattr(c, f, type(getattr(c, f))(v))
        return c

    @classmethod
    def from_c(cls, c: Any) -> "LutDesc":
        return cls(**{f: getattr(c, f) for f in cls._FIELDS})

    def resolved(self) -> "LutDesc":
        """A LutDesc with every field filled (library defaults applied)."""
        return LutDesc.from_c(self.to_c())

    def size_bytes(self) -> int:
        return lut_size_bytes(self)

    def texel_to_params(self, x: float, y: float = 0.0) -> Tuple[float, float]:
        return lut_texel_to_params(self, x, y)

    def params_to_uv(self, distance_m: float, row_parameter: float = 0.0) -> Tuple[float, float]:
        return lut_params_to_uv(self, distance_m, row_parameter)


LutDescLike = Union[LutDesc, Mapping[str, Any], None]


def _as_desc(desc: LutDescLike, fields: Optional[Dict[str, Any]],
             function: str = "lut") -> "LutDesc":
    if desc is None:
        desc = LutDesc()
    elif isinstance(desc, dict):
        check_keywords(function, desc, LutDesc._FIELDS + ("half",))
        desc = LutDesc(**desc)
    elif not isinstance(desc, LutDesc):
        raise TypeError("desc: expected a LutDesc, dict or None")
    if fields:
        d = LutDesc(**{f: getattr(desc, f) for f in LutDesc._FIELDS})
        for k, v in fields.items():
            if k == "half":
                d.texel_format = N.TEXEL_FORMAT_RGBA16F if v else N.TEXEL_FORMAT_RGBA32F
            elif k in LutDesc._FIELDS:
                setattr(d, k, v)
            else:
                raise unknown_keyword(function, k, LutDesc._FIELDS + ("half",))
        desc = d
    return desc


def lut_size_bytes(desc: LutDescLike = None, **fields: Any) -> int:
    """Bytes of the texels of a LUT (fields: any LutDesc field, half=)."""
    c = _as_desc(desc, fields, "lut_size_bytes").to_c()
    n = ctypes.c_uint64()
    N.call("aerial_lut_size_bytes", ctypes.byref(c), ctypes.byref(n))
    return n.value


_ATM_FIELDS = ("turbidity", "observer_height_m", "model")


def lut(desc: LutDescLike = None, atmosphere: AtmosphereLike = None, *,
        context: Optional[Context] = None, camera: Any = None, out: Optional[np.ndarray] = None,
        **fields: Any) -> np.ndarray:
    """Fill a LUT → numpy array (H, W, 4), float32 (or float16 for rgba16f / half=True).

    fields: any LutDesc field (layout='distance-turbidity', width=, height=, max_distance_m=, ...,
    half=) and atmosphere fields (turbidity=, observer_height_m=, model=). `out` may be a
    caller array to fill: exactly the LUT's shape (H, W, 4), its dtype, C-contiguous and writable
    (InvalidArgumentError, BufferTooSmallError for a smaller one, TypeError for another dtype,
    naming `out` and the expected and given shapes).
    """
    check_keywords("lut", fields, LutDesc._FIELDS + ("half",) + _ATM_FIELDS,
                   ("desc", "atmosphere", "context", "camera", "out"))
    atm_kw = {k: fields.pop(k) for k in list(fields) if k in _ATM_FIELDS}
    d = _as_desc(desc, fields)
    c = d.to_c()
    atm = as_atmosphere(atmosphere, **atm_kw).to_c()
    height = 1 if c.layout == N.LUT_LAYOUT_DISTANCE else c.height
    dtype = np.float16 if c.texel_format == N.TEXEL_FORMAT_RGBA16F else np.float32
    shape = (max(height, 0), max(c.width, 0), 4)
    if out is None:
        out = np.empty(shape, dtype=dtype)
    else:
        output_array(out, "out", dtype)
        if out.shape != shape:
            # smaller than the LUT: the capacity is too small (as the C call would say)
            error = BufferTooSmallError if out.size < int(np.prod(shape)) else InvalidArgumentError
            raise error("out: shape %s, expected %s (height, width, RGBA) for this LUT; the "
                        "capacity of %d bytes needs %d" % (tuple(out.shape), shape, out.nbytes,
                                                           int(np.prod(shape)) * out.itemsize))
        if not out.flags.c_contiguous:
            raise InvalidArgumentError("out: expected a writable C-contiguous numpy array")
    with context_for(context, camera) as ctx:
        N.call("aerial_lut_fill", ctx.handle, ctypes.byref(atm), ctypes.byref(c),
               ctypes.c_void_p(out.ctypes.data) if out.size else None, out.nbytes)
    return out


def lut_write_exr(path: PathLike, texels: ArrayLike, desc: LutDescLike = None,
                  **fields: Any) -> None:
    """Write a filled LUT as OpenEXR (R, G, B, A; FLOAT or HALF as the texel format). Texels of
    another float or integer dtype are converted (one copy) to the texel format's dtype."""
    d = _as_desc(desc, fields, "lut_write_exr")
    c = d.to_c()
    want = np.float16 if c.texel_format == N.TEXEL_FORMAT_RGBA16F else np.float32
    t = np.asarray(texels)
    if t.dtype != want and t.dtype.kind in "biuf":
        t = np.ascontiguousarray(t, dtype=want)  # a copy, only when the dtype differs
    t = np.ascontiguousarray(t)
    if t.dtype != want:
        raise InvalidArgumentError("texels: dtype %s does not match the descriptor's texel format "
                                   "(%s)" % (t.dtype, np.dtype(want).name))
    need = lut_size_bytes(d)
    if t.nbytes < need:
        raise InvalidArgumentError("texels: %d bytes, the descriptor needs %d" % (t.nbytes, need))
    N.call("aerial_lut_write_exr", ctypes.byref(c), ctypes.c_void_p(t.ctypes.data),
           N.encode(path, "path"))


write_exr = lut_write_exr


def lut_texel_to_params(desc: LutDescLike, x: float, y: float = 0.0) -> Tuple[float, float]:
    """(distance_m, row_parameter) at texel position (x, y) (column, row; may be fractional)."""
    c = _as_desc(desc, None, "lut_texel_to_params").to_c()
    s, p = ctypes.c_double(), ctypes.c_double()
    N.call("aerial_lut_texel_to_params", ctypes.byref(c), float(x), float(y), ctypes.byref(s),
           ctypes.byref(p))
    return s.value, p.value


def lut_params_to_uv(desc: LutDescLike, distance_m: float,
                     row_parameter: float = 0.0) -> Tuple[float, float]:
    """Normalised (u_tex, v_tex) to sample for (s, parameter), half-texel offsets included."""
    c = _as_desc(desc, None, "lut_params_to_uv").to_c()
    u, v = ctypes.c_double(), ctypes.c_double()
    N.call("aerial_lut_params_to_uv", ctypes.byref(c), float(distance_m), float(row_parameter),
           ctypes.byref(u), ctypes.byref(v))
    return u.value, v.value


__all__ = ["LutDesc", "attenuation", "attenuation_reference", "lut", "lut_layout_from_name",
           "lut_layout_name", "lut_params_to_uv", "lut_size_bytes", "lut_texel_to_params",
           "lut_write_exr", "write_exr"]
