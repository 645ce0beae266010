"""CPU rendering on images with depth: Eq. 16 (apply), its inverse (remove), Eq. 18 (transfer).

Images: uint8 H×W×3|4 (sRGB-encoded; BGR with format='bgr8') or float32 H×W×3|4 (linear).
depth: float32 H×W metres, 0 or +inf = no geometry (those pixels are left bit-identical).
By default a new output array is returned; out=image works in place.
"""

from __future__ import annotations

import ctypes
from dataclasses import dataclass
from typing import Any, List, Optional, Tuple, Union

import numpy as np

from . import _native as N
from .atmosphere import AtmosphereLike, as_atmosphere
from .context import context_for
from .errors import InvalidArgumentError
from ._keywords import check_keywords
from ._types import ArrayLike, RGBLike
from .context import Context
from .images import FormatLike, TransferLike, View, output_array

_ATMOSPHERE_FIELDS = ("turbidity", "observer_height_m", "model")
_APPLY_NAMED = ("image", "depth", "atmosphere", "airlight_rgb", "out", "context", "exact",
                "thread_count", "mask", "view_azimuth", "airlight_ring", "format", "transfer",
                "return_report")
RenderResult = Union[np.ndarray, Tuple[np.ndarray, "RenderReport"]]


@dataclass
class RenderReport:
    pixels_processed: int
    pixels_skipped: int
    skip_distance_m: float
    pixels_below_floor: int
    # float remove/transfer: pixels whose result exceeds the largest float, written as it
    pixels_overflowed: int = 0


def render_options(airlight_rgb: Optional[RGBLike] = None, *, exact: Optional[bool] = None,
                   thread_count: Optional[int] = None, remove_gamma_floor: Optional[float] = None,
                   target_airlight_rgb: Optional[RGBLike] = None,
                   remove_fail_below_floor: Optional[bool] = None) -> Any:
    o = N.defaults(N.RenderOptions_c, "aerial_render_options_defaults")
    if remove_fail_below_floor is not None:
        o.remove_fail_below_floor = int(bool(remove_fail_below_floor))
    if exact is not None:
        o.exact = int(bool(exact))
    if thread_count is not None:
        o.thread_count = int(thread_count)
    if airlight_rgb is not None:
        o.airlight_rgb = (ctypes.c_double * 3)(*_rgb(airlight_rgb, "airlight_rgb"))
    if target_airlight_rgb is not None:
        o.target_airlight_rgb = (ctypes.c_double * 3)(*_rgb(target_airlight_rgb,
                                                            "target_airlight_rgb"))
    if remove_gamma_floor is not None:
        o.remove_gamma_floor = float(remove_gamma_floor)
    return o


def _rgb(v: RGBLike, name: str) -> List[float]:
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.shape[0] == 1:
        a = np.repeat(a, 3)
    if a.shape[0] != 3:
        raise InvalidArgumentError("%s: expected 3 values (linear RGB), got %d" % (name, a.shape[0]))
    return [float(x) for x in a]


class _Call:
    """Views and options of one apply/remove/transfer call (kept alive until it returns)."""

    def __init__(self, image, depth, out, format, transfer, options, mask, view_azimuth,
                 airlight_ring):
        self.src = View(image, "src", format=format, transfer=transfer)
        self.depth = View(depth, "depth", format="r32f")
        if out is not None:
            # never converted: the exact dtype of the (possibly converted) source
            output_array(out, "out", self.src.array.dtype if out is not image else None)
        if out is None:
            # Start from a copy so that pixels the library leaves alone (no geometry, masked) hold
            # the source values whether or not it writes them into a separate dst.
            out = np.array(self.src.array, copy=True)
        self.out_array = out
        self.dst = self.src if out is self.src.array else View(out, "out", format=format,
                                                                transfer=transfer, writable=True)
        if out is image and self.src.array is not image:
            raise InvalidArgumentError("out: in-place output needs a C-contiguous image")
        self.options = options
        self.keep = []
        if mask is not None:
            m = View(mask, "mask", format="r8")
            self.keep.append(m)
            options.mask = m.pointer
        if view_azimuth is not None:
            az = View(np.asarray(view_azimuth, dtype=np.float32), "view_azimuth", format="r32f")
            self.keep.append(az)
            options.view_azimuth = az.pointer
        if airlight_ring is not None:
            ring = np.ascontiguousarray(airlight_ring, dtype=np.float32)
            if ring.ndim != 2 or ring.shape[1] != 3:
                raise InvalidArgumentError("airlight_ring: shape %s, expected (K, 3)" % (ring.shape,))
            self.keep.append(ring)
            options.airlight_ring_rgb = ring.ctypes.data_as(N.c_float_p)
            options.airlight_ring_count = ring.shape[0]
        self.report = N.defaults(N.RenderReport_c, "aerial_render_report_defaults")

    def result(self, return_report):
        r = self.report
        rep = RenderReport(r.pixels_processed, r.pixels_skipped, r.skip_distance_m,
                           r.pixels_below_floor, r.pixels_overflowed)
        return (self.out_array, rep) if return_report else self.out_array


def _run(fn, context, atmospheres, image, depth, out, format, transfer, options, mask,
         view_azimuth, airlight_ring, return_report):
    call = _Call(image, depth, out, format, transfer, options, mask, view_azimuth, airlight_ring)
    atm_c = [a.to_c() for a in atmospheres]
    with context_for(context) as ctx:
        N.call(fn, ctx.handle, *[ctypes.byref(a) for a in atm_c], call.src.ref, call.depth.ref,
               call.dst.ref, ctypes.byref(call.options), ctypes.byref(call.report))
    return call.result(return_report)


def apply(image: ArrayLike, depth: ArrayLike, atmosphere: AtmosphereLike = None,
          airlight_rgb: RGBLike = (1.0, 1.0, 1.0), *, out: Optional[np.ndarray] = None,
          context: Optional[Context] = None, exact: Optional[bool] = None,
          thread_count: Optional[int] = None, mask: Optional[ArrayLike] = None,
          view_azimuth: Optional[ArrayLike] = None, airlight_ring: Optional[ArrayLike] = None,
          format: Optional[FormatLike] = None, transfer: Optional[TransferLike] = None,
          return_report: bool = False, **atmosphere_fields: Any) -> RenderResult:
    """Eq. 16: I = I0·Γ(s) + I∞·(1 − Γ(s)) per pixel with s = depth.

    image/depth: uint8 or float32 arrays are read in place; float64, other dtypes and lists are
    converted to float32 once (the result is then float32). atmosphere_fields: turbidity=,
    observer_height_m=, model= (override `atmosphere`)."""
    check_keywords("apply", atmosphere_fields, _ATMOSPHERE_FIELDS, _APPLY_NAMED)
    o = render_options(airlight_rgb, exact=exact, thread_count=thread_count)
    return _run("aerial_render_apply", context, [as_atmosphere(atmosphere, **atmosphere_fields)], image,
                depth, out, format, transfer, o, mask, view_azimuth, airlight_ring, return_report)


def remove(image: ArrayLike, depth: ArrayLike, atmosphere: AtmosphereLike = None,
           airlight_rgb: RGBLike = (1.0, 1.0, 1.0), *, out: Optional[np.ndarray] = None,
           context: Optional[Context] = None, exact: Optional[bool] = None,
           thread_count: Optional[int] = None, remove_gamma_floor: Optional[float] = None,
           remove_fail_below_floor: Optional[bool] = None, mask: Optional[ArrayLike] = None,
           view_azimuth: Optional[ArrayLike] = None, airlight_ring: Optional[ArrayLike] = None,
           format: Optional[FormatLike] = None, transfer: Optional[TransferLike] = None,
           return_report: bool = False, **atmosphere_fields: Any) -> RenderResult:
    """Inverse Eq. 16: I0 = I∞ + (I − I∞) / max(Γ, remove_gamma_floor), clamped below at 0.
    remove_fail_below_floor=True: OutOfDomainError (nothing written) where the floor would clamp.
    Inputs convert as for apply()."""
    check_keywords("remove", atmosphere_fields, _ATMOSPHERE_FIELDS,
                   _APPLY_NAMED + ("remove_gamma_floor", "remove_fail_below_floor"))
    o = render_options(airlight_rgb, exact=exact, thread_count=thread_count,
                       remove_gamma_floor=remove_gamma_floor,
                       remove_fail_below_floor=remove_fail_below_floor)
    return _run("aerial_render_remove", context, [as_atmosphere(atmosphere, **atmosphere_fields)], image,
                depth, out, format, transfer, o, mask, view_azimuth, airlight_ring, return_report)


def transfer(image: ArrayLike, depth: ArrayLike, from_atmosphere: AtmosphereLike,
             to_atmosphere: AtmosphereLike, from_airlight_rgb: RGBLike = (1.0, 1.0, 1.0),
             to_airlight_rgb: RGBLike = (1.0, 1.0, 1.0), *, out: Optional[np.ndarray] = None,
             context: Optional[Context] = None, exact: Optional[bool] = None,
             thread_count: Optional[int] = None, remove_gamma_floor: Optional[float] = None,
             mask: Optional[ArrayLike] = None, view_azimuth: Optional[ArrayLike] = None,
             airlight_ring: Optional[ArrayLike] = None, format: Optional[FormatLike] = None,
             transfer: Optional[TransferLike] = None,
             return_report: bool = False) -> RenderResult:
    """Eq. 18: re-render an image seen through `from_atmosphere` as seen through `to_atmosphere`:
    I = I∞² + (I − I∞¹)·(I∞²/I∞¹)·min(Γ²/Γ¹, 1/remove_gamma_floor), clamped below at 0."""
    o = render_options(from_airlight_rgb, exact=exact, thread_count=thread_count,
                       target_airlight_rgb=to_airlight_rgb, remove_gamma_floor=remove_gamma_floor)
    return _run("aerial_render_transfer", context,
                [as_atmosphere(from_atmosphere), as_atmosphere(to_atmosphere)], image, depth, out,
                format, transfer, o, mask, view_azimuth, airlight_ring, return_report)


__all__ = ["RenderReport", "apply", "remove", "render_options", "transfer"]
