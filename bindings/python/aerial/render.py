"""CPU rendering on images with depth: Eq. 16 (apply), its inverse (remove), Eq. 18 (transfer).

Images: uint8 H×W×3|4 (sRGB-encoded; BGR with format='bgr8') or float32 H×W×3|4 (linear).
depth: float32 H×W metres, 0 or +inf = no geometry (those pixels are left bit-identical).
By default a new output array is returned; out=image works in place.
"""

import ctypes
from dataclasses import dataclass

import numpy as np

from . import _native as N
from .atmosphere import as_atmosphere
from .context import context_for
from .errors import InvalidArgumentError
from .images import View, output_array


@dataclass
class RenderReport:
    pixels_processed: int
    pixels_skipped: int
    skip_distance_m: float
    pixels_below_floor: int


def render_options(airlight_rgb=None, *, exact=None, thread_count=None, remove_gamma_floor=None,
                   target_airlight_rgb=None, remove_fail_below_floor=None):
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


def _rgb(v, name):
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
            output_array(out, "out")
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
                           r.pixels_below_floor)
        return (self.out_array, rep) if return_report else self.out_array


def _run(fn, context, atmospheres, image, depth, out, format, transfer, options, mask,
         view_azimuth, airlight_ring, return_report):
    call = _Call(image, depth, out, format, transfer, options, mask, view_azimuth, airlight_ring)
    atm_c = [a.to_c() for a in atmospheres]
    with context_for(context) as ctx:
        N.call(fn, ctx.handle, *[ctypes.byref(a) for a in atm_c], call.src.ref, call.depth.ref,
               call.dst.ref, ctypes.byref(call.options), ctypes.byref(call.report))
    return call.result(return_report)


def apply(image, depth, atmosphere=None, airlight_rgb=(1.0, 1.0, 1.0), *, out=None, context=None,
          exact=None, thread_count=None, mask=None, view_azimuth=None, airlight_ring=None,
          format=None, transfer=None, return_report=False, **atmosphere_fields):
    """Eq. 16: I = I0·Γ(s) + I∞·(1 − Γ(s)) per pixel with s = depth."""
    o = render_options(airlight_rgb, exact=exact, thread_count=thread_count)
    return _run("aerial_apply", context, [as_atmosphere(atmosphere, **atmosphere_fields)], image,
                depth, out, format, transfer, o, mask, view_azimuth, airlight_ring, return_report)


def remove(image, depth, atmosphere=None, airlight_rgb=(1.0, 1.0, 1.0), *, out=None,
           context=None, exact=None, thread_count=None, remove_gamma_floor=None,
           remove_fail_below_floor=None, mask=None, view_azimuth=None, airlight_ring=None,
           format=None, transfer=None, return_report=False, **atmosphere_fields):
    """Inverse Eq. 16: I0 = I∞ + (I − I∞) / max(Γ, remove_gamma_floor), clamped below at 0.
    remove_fail_below_floor=True: OutOfDomainError (nothing written) where the floor would clamp."""
    o = render_options(airlight_rgb, exact=exact, thread_count=thread_count,
                       remove_gamma_floor=remove_gamma_floor,
                       remove_fail_below_floor=remove_fail_below_floor)
    return _run("aerial_remove", context, [as_atmosphere(atmosphere, **atmosphere_fields)], image,
                depth, out, format, transfer, o, mask, view_azimuth, airlight_ring, return_report)


def transfer(image, depth, from_atmosphere, to_atmosphere, from_airlight_rgb=(1.0, 1.0, 1.0),
             to_airlight_rgb=(1.0, 1.0, 1.0), *, out=None, context=None, exact=None,
             thread_count=None, remove_gamma_floor=None, mask=None, view_azimuth=None,
             airlight_ring=None, format=None, transfer=None, return_report=False):
    """Eq. 18: re-render an image seen through `from_atmosphere` as seen through `to_atmosphere`:
    I = I∞² + (I − I∞¹)·(I∞²/I∞¹)·min(Γ²/Γ¹, 1/remove_gamma_floor), clamped below at 0."""
    o = render_options(from_airlight_rgb, exact=exact, thread_count=thread_count,
                       target_airlight_rgb=to_airlight_rgb, remove_gamma_floor=remove_gamma_floor)
    return _run("aerial_transfer", context,
                [as_atmosphere(from_atmosphere), as_atmosphere(to_atmosphere)], image, depth, out,
                format, transfer, o, mask, view_azimuth, airlight_ring, return_report)
