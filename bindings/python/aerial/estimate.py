"""Turbidity estimation (Sect. 3, Eq. 9) from sky frames or explicit samples; airlight I∞."""

import ctypes
from dataclasses import dataclass, field

import numpy as np

from . import _native as N
from .errors import InvalidArgumentError, NotConvergedError
from .images import View
from .projection import as_projection
from .sky import Direction, as_direction

_ROBUST = {"auto": N.ROBUST_AUTO, "off": N.ROBUST_OFF, "ransac": N.ROBUST_RANSAC}
_TERMINATION = {N.TERMINATION_CONVERGED: "converged",
                N.TERMINATION_NO_CONVERGENCE: "no_convergence", N.TERMINATION_FAILURE: "failure"}
_OPTION_FIELDS = ("sample_count", "seed", "robust_mode", "ransac_iterations", "ransac_threshold",
                  "refine_sun", "min_elevation_rad", "sun_exclusion_rad", "saturation_level",
                  "dark_level", "turbidity_min", "turbidity_max", "luminance_weights")


@dataclass
class EstimateResult:
    turbidity: float
    turbidity_sigma: float
    termination: str
    iterations: int
    initial_cost: float
    final_cost: float
    samples_used: int
    inliers: int
    robust_used: bool
    flags: int
    sun: Direction
    airlight_rgb: np.ndarray = field(repr=False)

    @property
    def usable(self):
        return self.termination != "failure"

    @classmethod
    def from_c(cls, r):
        return cls(r.turbidity, r.turbidity_sigma, _TERMINATION.get(r.termination, str(r.termination)),
                   r.iterations, r.initial_cost, r.final_cost, r.samples_used, r.inliers,
                   bool(r.robust_used), r.flags, Direction(r.sun.zenith_rad, r.sun.azimuth_rad),
                   np.array(r.airlight_rgb[:]) if r.flags & N.ESTIMATE_AIRLIGHT_SET else None)


def estimate_options(**options):
    """aerial_estimate_options from aerial_estimate_options_defaults() with keyword overrides.

    robust_mode may be 'auto' | 'off' | 'ransac'; refine_sun a bool; sky_mask (R8 uint8 H×W)
    is handled by the callers (it must stay alive during the call).
    """
    o = N.defaults(N.EstimateOptions_c, "aerial_estimate_options_defaults")
    for k, v in options.items():
        if k not in _OPTION_FIELDS:
            raise TypeError("unknown estimate option %r (known: %s)" % (k, ", ".join(_OPTION_FIELDS)))
        if v is None:
            continue
        if k == "robust_mode" and isinstance(v, str):
            try:
                v = _ROBUST[v.lower()]
            except KeyError:
                raise InvalidArgumentError("robust_mode = %r: expected auto, off or ransac" % v) \
                    from None
        if k == "luminance_weights":
            v = (ctypes.c_double * 3)(*np.asarray(v, dtype=np.float64).reshape(3))
        elif k in ("sample_count", "robust_mode", "ransac_iterations", "refine_sun", "seed"):
            v = int(v)
        else:
            v = float(v)
        setattr(o, k, v)
    return o


def _run(fn, args, result):
    status = N.LIB.function(fn)(*args)
    if status != N.AERIAL_OK:
        e = N.errors.from_status(status, N.last_error(), function=fn)
        if isinstance(e, NotConvergedError):
            e.result = EstimateResult.from_c(result)
        raise e
    return EstimateResult.from_c(result)


def estimate_turbidity(sky, sun, projection=None, *, sky_mask=None, transfer=None, **options):
    """Estimate T from a sky frame (uint8 sRGB or float32 linear, H×W×3|4) and the sun direction.

    projection: Projection / kind name / None (fisheye-equidistant of the frame's size).
    options: aerial_estimate_options fields (sample_count=, seed=, robust_mode=, refine_sun=, ...).
    Raises NotConvergedError (with .result) when the solver gave up.
    """
    v = View(sky, "sky", transfer=transfer)
    proj = as_projection(projection, width=v.c.width, height=v.c.height)
    o = estimate_options(**options)
    mask_view = None
    if sky_mask is not None:
        mask_view = View(sky_mask, "sky_mask", format="r8")
        o.sky_mask = mask_view.pointer
    r = N.defaults(N.EstimateResult_c, "aerial_estimate_result_defaults")
    return _run("aerial_estimate_turbidity",
                (v.ref, ctypes.byref(proj), as_direction(sun, "sun"), ctypes.byref(o),
                 ctypes.byref(r)), r)


def estimate_turbidity_samples(directions, luminance, sun, **options):
    """Estimate T from explicit samples: directions (N, 2) [zenith_rad, azimuth_rad] and
    relative luminances (N,), any positive scale."""
    d = np.ascontiguousarray(directions, dtype=np.float64)
    lum = np.ascontiguousarray(luminance, dtype=np.float64).reshape(-1)
    if d.ndim != 2 or d.shape[1] != 2 or d.shape[0] != lum.shape[0]:
        raise InvalidArgumentError("directions: shape %s, expected (%d, 2) to match luminance"
                                   % (d.shape, lum.shape[0]))
    # aerial_direction is two doubles: a C-contiguous (N, 2) float64 array has its layout.
    dirs = d.ctypes.data_as(ctypes.POINTER(N.Direction_c)) if d.shape[0] else None
    o = estimate_options(**options)
    r = N.defaults(N.EstimateResult_c, "aerial_estimate_result_defaults")
    return _run("aerial_estimate_turbidity_samples",
                (dirs, lum.ctypes.data_as(N.c_double_p) if lum.size else None, int(lum.shape[0]),
                 as_direction(sun, "sun"), ctypes.byref(o), ctypes.byref(r)), r)


def airlight_estimate(sky, projection=None, band_rad=np.radians(10.0), percentile=95.0,
                      transfer=None):
    """I∞,c: robust high percentile of the horizon band's sky pixels → np.array(3), linear RGB."""
    v = View(sky, "sky", transfer=transfer)
    proj = as_projection(projection, width=v.c.width, height=v.c.height)
    out = (ctypes.c_double * 3)()
    N.call("aerial_airlight_estimate", v.ref, ctypes.byref(proj), float(band_rad),
           float(percentile), out)
    return np.array(out[:])


def airlight_ring_estimate(sky, ring_count, projection=None, band_rad=np.radians(10.0),
                           percentile=95.0, transfer=None):
    """Per-azimuth airlight: (ring_count, 3) float32, sector k centred at azimuth 2πk/ring_count
    (the airlight_ring argument of apply/remove/transfer)."""
    v = View(sky, "sky", transfer=transfer)
    proj = as_projection(projection, width=v.c.width, height=v.c.height)
    out = np.zeros((max(int(ring_count), 1), 3), dtype=np.float32)
    N.call("aerial_airlight_ring_estimate", v.ref, ctypes.byref(proj), float(band_rad),
           float(percentile), int(ring_count), out.ctypes.data_as(ctypes.POINTER(ctypes.c_float)))
    return out
