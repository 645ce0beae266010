"""Turbidity estimation (Sect. 3, Eq. 9) from sky frames or explicit samples; airlight I∞.

Either sky model can be fitted (sky_model='preetham' (default) | 'hosek-wilkie'). Every result
carries the model's own `turbidity` and the `attenuation_turbidity` that drives Γ, LUTs and apply
(equal for Preetham). A fit the library flags as poor (AERIAL_ESTIMATE_POOR_FIT) lists its reasons
in `result.warnings` and is reported with `warnings.warn(..., PoorFitWarning)`.
"""

from __future__ import annotations

import ctypes
import math
import warnings as _warnings
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from . import _native as N
from .errors import InvalidArgumentError, NotConvergedError, PoorFitWarning
from ._keywords import check_keywords
from ._types import ArrayLike, SkyModelLike
from .camera_profile import CameraProfile, CameraProfileLike, as_camera_profile
from .images import TransferLike, View
from .projection import ProjectionLike, as_projection
from .sky import Direction, DirectionLike, as_direction, sky_model_from, sky_model_name

_REFINE_SUN = {"off": N.REFINE_SUN_OFF, "full": N.REFINE_SUN_FULL, "azimuth": N.REFINE_SUN_AZIMUTH}
_ROBUST = {"auto": N.ROBUST_MODE_AUTO, "off": N.ROBUST_MODE_OFF, "ransac": N.ROBUST_MODE_RANSAC}
# response=: aerial_response_mode by the CLI's names (--response auto|held|fit); the library's
# name of the last (aerial_response_mode_name) is "fit-exponent", taken too
_RESPONSE = {"auto": N.RESPONSE_MODE_AUTO, "held": N.RESPONSE_MODE_HELD,
             "fit": N.RESPONSE_MODE_FIT_EXPONENT, "fit-exponent": N.RESPONSE_MODE_FIT_EXPONENT}
_TERMINATION = {N.TERMINATION_CONVERGED: "converged",
                N.TERMINATION_NO_CONVERGENCE: "no_convergence", N.TERMINATION_FAILURE: "failure"}
_OPTION_FIELDS = ("sample_count", "seed", "robust_mode", "ransac_iterations", "ransac_threshold",
                  "refine_sun", "min_elevation_rad", "sun_exclusion_rad", "saturation_level",
                  "dark_level", "turbidity_min", "turbidity_max", "luminance_weights",
                  # appended in 0.2.0
                  "sky_model", "ground_albedo", "sun_search_rad", "circumsolar_rad",
                  "poor_fit_residual_rms", "poor_fit_inlier_fraction", "poor_fit_sun_moved_rad",
                  # the camera response (keyword response= sets the C field response_mode)
                  "response", "response_exponent")
_INT_OPTIONS = ("sample_count", "robust_mode", "ransac_iterations", "refine_sun", "seed",
                "sky_model", "response")
# keyword -> aerial_estimate_options field where they differ
_OPTION_C_FIELDS = {"response": "response_mode"}
# The sky models' turbidity domains: what turbidity_min/max = 0 stands for.
_MODEL_DOMAIN = {N.SKY_MODEL_PREETHAM: (N.SKY_TURBIDITY_MIN, N.SKY_TURBIDITY_MAX),
                 N.SKY_MODEL_HOSEK_WILKIE: (N.HOSEK_TURBIDITY_MIN, N.HOSEK_TURBIDITY_MAX)}


def _angle_between(a, b):
    """Great-circle angle (rad) between two Direction-likes."""
    c = (math.sin(a.zenith_rad) * math.sin(b.zenith_rad) * math.cos(a.azimuth_rad - b.azimuth_rad)
         + math.cos(a.zenith_rad) * math.cos(b.zenith_rad))
    return math.acos(max(-1.0, min(1.0, c)))


def effective_turbidity_bounds(sky_model: SkyModelLike, turbidity_min: float = 0.0,
                               turbidity_max: float = 0.0) -> Tuple[float, float]:
    """The (min, max) a fit uses: the options' bounds with 0 replaced by the sky model's domain
    (Preetham [1.7, 25], Hosek–Wilkie [1, 10])."""
    lo, hi = _MODEL_DOMAIN.get(sky_model_from(sky_model), (float("nan"), float("nan")))
    return (turbidity_min if turbidity_min else lo, turbidity_max if turbidity_max else hi)


def poor_fit_reasons(result: Any, options: Any, given_sun: Any = None) -> List[str]:
    """Human-readable reasons, one per poor-fit flag of an aerial_estimate_result (ctypes struct)
    fitted with `options` (aerial_estimate_options struct); given_sun: the sun passed in (for how
    far the refined one moved)."""
    f = result.flags
    model = sky_model_name(result.sky_model) or str(result.sky_model)
    reasons = []
    if f & N.ESTIMATE_NO_STRUCTURE:
        reasons.append("no usable sky structure (uniform, noise or too few distinct directions): "
                       "T = %.3f means nothing, turbidity_sigma = %g"
                       % (result.turbidity, result.turbidity_sigma))
    if f & N.ESTIMATE_HIGH_RESIDUAL:
        reasons.append("high residual: RMS log-luminance residual %.3f > poor_fit_residual_rms %.3f"
                       % (result.residual_rms, options.poor_fit_residual_rms))
    if f & N.ESTIMATE_FEW_INLIERS:
        fitted = result.samples_used - result.circumsolar_excluded
        frac = result.inliers / fitted if fitted > 0 else 0.0
        reasons.append("few inliers: %d of %d fitted samples (%.0f %%) < poor_fit_inlier_fraction "
                       "%.0f %%" % (result.inliers, fitted, 100 * frac,
                                    100 * options.poor_fit_inlier_fraction))
    if f & N.ESTIMATE_AT_BOUND:
        lo, hi = effective_turbidity_bounds(result.sky_model, options.turbidity_min,
                                            options.turbidity_max)
        side = "lower" if abs(result.turbidity - lo) <= abs(result.turbidity - hi) else "upper"
        reasons.append("turbidity at a bound: T = %.3f on the %s bound of [%g, %g] (%s)"
                       % (result.turbidity, side, lo, hi,
                          "the %s model's domain" % model
                          if not (options.turbidity_min or options.turbidity_max)
                          else "turbidity_min/turbidity_max"))
    if f & N.ESTIMATE_SUN_MOVED:
        if given_sun is not None:
            moved = math.degrees(_angle_between(result.sun, given_sun))
            reasons.append("sun moved: the refined sun is %.1f° from the given one (> "
                           "poor_fit_sun_moved_rad %.1f°)"
                           % (moved, math.degrees(options.poor_fit_sun_moved_rad)))
        else:
            reasons.append("sun moved: the refined sun is more than poor_fit_sun_moved_rad %.1f° "
                           "from the given one" % math.degrees(options.poor_fit_sun_moved_rad))
    if f & N.ESTIMATE_NOT_SEPARABLE:
        reasons.append("T and the camera response cannot be told apart on this frame (response "
                       "exponent %.3f, correlation with T %.2f): T = %.3f is not determined; give "
                       "the camera's response (response='held', response_exponent=p) or more of "
                       "the sky" % (result.response_exponent, result.turbidity_response_correlation,
                                    result.turbidity))
    if f & N.ESTIMATE_NEAR_BOUND:
        lo, hi = effective_turbidity_bounds(result.sky_model, options.turbidity_min,
                                            options.turbidity_max)
        reasons.append("T = %.3f lies within one sigma (%.3f) of a bound of the fitted range "
                       "[%g, %g]: the sky does not decide T inside it"
                       % (result.turbidity, result.turbidity_sigma, lo, hi))
    if f & N.ESTIMATE_SUN_MISMATCH:
        reasons.append("the sky points to another sun: a sun far from the one used fits with "
                       "%.0f %% of its residual (< SUN_MISMATCH_COST_RATIO %.0f %%); the sun's "
                       "direction or the projection (kind, north_rad, fov_rad, mirrored) is likely "
                       "wrong" % (100 * result.sun_mismatch_cost_ratio,
                                  100 * N.SUN_MISMATCH_COST_RATIO))
    if f & N.ESTIMATE_POOR_FIT and not reasons:
        reasons.append("poor fit (flags 0x%x)" % f)
    return reasons


def _options_dict(o):
    """The option values a fit used (plain Python; sky_mask left out)."""
    d = {}
    for k in _OPTION_FIELDS:
        v = getattr(o, _OPTION_C_FIELDS.get(k, k))
        d[k] = list(v) if k == "luminance_weights" else v
    d["sky_model"] = sky_model_name(o.sky_model) or o.sky_model
    d["robust_mode"] = {v: k for k, v in _ROBUST.items()}.get(o.robust_mode, o.robust_mode)
    d["refine_sun"] = {v: k for k, v in _REFINE_SUN.items()}.get(o.refine_sun, o.refine_sun)
    d["response"] = {v: k for k, v in _RESPONSE.items() if k != "fit-exponent"}.get(
        o.response_mode, o.response_mode)
    return d


@dataclass
class EstimateResult:
    """aerial_estimate_result. turbidity is the fitted model's own T; attenuation_turbidity the T
    that drives Γ (= turbidity for Preetham, its Preetham equivalent for Hosek–Wilkie).
    warnings: one human-readable string per poor-fit reason (empty for a trusted fit); options:
    the option values the fit used.

    The camera response: response_exponent p (decoded value ∝ luminance^p; fitted when flags has
    ESTIMATE_RESPONSE_FITTED, else as held) with its σ and corr(T, p) (0 when held). The parts of
    turbidity_sigma (the larger of the two): turbidity_sigma_fit from the fit's curvature and
    turbidity_sigma_sky from a jackknife over sectors of the sky (NaN when the model fits the sky
    within its noise: no jackknife is run, turbidity_sigma = turbidity_sigma_fit). sun_mismatch_cost_ratio: the
    lowest mean squared residual of a far sun over the fitted sun's (1: none fits better; below
    SUN_MISMATCH_COST_RATIO the flag ESTIMATE_SUN_MISMATCH)."""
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
    airlight_rgb: Optional[np.ndarray] = field(repr=False, default=None)
    sky_model: str = "preetham"
    circumsolar_excluded: int = 0
    ground_albedo: float = N.DEFAULT_GROUND_ALBEDO
    attenuation_turbidity: float = 0.0
    attenuation_turbidity_sigma: float = 0.0
    residual_rms: float = 0.0
    model_sigma: float = 0.0
    response_exponent: float = 1.0
    response_exponent_sigma: float = 0.0
    turbidity_response_correlation: float = 0.0
    turbidity_sigma_fit: float = 0.0
    turbidity_sigma_sky: float = 0.0
    sun_mismatch_cost_ratio: float = 1.0
    warnings: List[str] = field(default_factory=list)
    options: Optional[Dict[str, Any]] = field(repr=False, default=None)

    @property
    def usable(self) -> bool:
        """False when the fit failed or the sky has no usable structure (ESTIMATE_NO_STRUCTURE)."""
        return self.termination != "failure" and not self.flags & N.ESTIMATE_NO_STRUCTURE

    @property
    def response_fitted(self) -> bool:
        """AERIAL_ESTIMATE_RESPONSE_FITTED: response_exponent was fitted with T."""
        return bool(self.flags & N.ESTIMATE_RESPONSE_FITTED)

    @property
    def poor_fit(self) -> bool:
        """AERIAL_ESTIMATE_POOR_FIT: do not trust T (reasons in `warnings`)."""
        return bool(self.flags & N.ESTIMATE_POOR_FIT)

    @classmethod
    def from_c(cls, r: Any, options: Any = None, given_sun: Any = None) -> "EstimateResult":
        """From an aerial_estimate_result; options (aerial_estimate_options struct) and given_sun
        (the sun passed in) make the warnings name thresholds and how far the sun moved."""
        if options is None:
            options = N.defaults(N.EstimateOptions_c, "aerial_estimate_options_defaults")
        return cls(
            turbidity=r.turbidity, turbidity_sigma=r.turbidity_sigma,
            termination=_TERMINATION.get(r.termination, str(r.termination)),
            iterations=r.iterations, initial_cost=r.initial_cost, final_cost=r.final_cost,
            samples_used=r.samples_used, inliers=r.inliers, robust_used=bool(r.robust_used),
            flags=r.flags, sun=Direction(r.sun.zenith_rad, r.sun.azimuth_rad),
            airlight_rgb=np.array(r.airlight_rgb[:]) if r.flags & N.ESTIMATE_AIRLIGHT_SET else None,
            sky_model=sky_model_name(r.sky_model) or str(r.sky_model),
            circumsolar_excluded=r.circumsolar_excluded, ground_albedo=r.ground_albedo,
            attenuation_turbidity=r.attenuation_turbidity,
            attenuation_turbidity_sigma=r.attenuation_turbidity_sigma,
            residual_rms=r.residual_rms, model_sigma=r.model_sigma,
            response_exponent=r.response_exponent,
            response_exponent_sigma=r.response_exponent_sigma,
            turbidity_response_correlation=r.turbidity_response_correlation,
            turbidity_sigma_fit=r.turbidity_sigma_fit, turbidity_sigma_sky=r.turbidity_sigma_sky,
            sun_mismatch_cost_ratio=r.sun_mismatch_cost_ratio,
            warnings=poor_fit_reasons(r, options, given_sun),
            options=_options_dict(options))


def warn_poor_fit(result: Optional[EstimateResult], function: str, stacklevel: int = 3) -> None:
    """warnings.warn(PoorFitWarning) with the reasons when the result is flagged POOR_FIT."""
    if result is not None and result.poor_fit:
        _warnings.warn(PoorFitWarning(
            "%s: poor fit (%s, T = %.3f, attenuation T = %.3f): %s"
            % (function, result.sky_model, result.turbidity, result.attenuation_turbidity,
               "; ".join(result.warnings)), result=result), stacklevel=stacklevel + 1)


def estimate_options(**options: Any) -> Any:
    """aerial_estimate_options from aerial_estimate_options_defaults() with keyword overrides.

    robust_mode may be 'auto' | 'off' | 'ransac'; refine_sun 'off' | 'full' (zenith and azimuth;
    True) | 'azimuth' (only the azimuth: for a sun from time and place); sky_model 'preetham' |
    'hosek-wilkie' (or the aerial_sky_model int); ground_albedo ∈ [0, 1] (Hosek–Wilkie);
    turbidity_min/max 0 (the default) = the sky model's domain. response (the C field
    response_mode): 'auto' (default: fit the exponent for 8-bit frames, hold response_exponent for
    float frames and samples) | 'held' (value ∝ luminance^response_exponent after the frame's
    transfer is decoded) | 'fit' (fit the exponent in [0.2, 3] with T); response_exponent: the
    held p, default 1 (linear). sky_mask (R8 uint8 H×W) is handled
    by the callers (it must stay alive during the call).
    """
    check_keywords("estimate_options", options, _OPTION_FIELDS)
    return _estimate_options(options)


def _estimate_options(options: Dict[str, Any]) -> Any:
    """estimate_options() of keywords the public caller has checked (check_keywords)."""
    o = N.defaults(N.EstimateOptions_c, "aerial_estimate_options_defaults")
    for k, v in options.items():
        if v is None:
            continue
        if k == "robust_mode" and isinstance(v, str):
            try:
                v = _ROBUST[v.lower()]
            except KeyError:
                raise InvalidArgumentError("robust_mode = %r: expected auto, off or ransac" % v) \
                    from None
        if k == "sky_model":
            v = sky_model_from(v)
        if k == "response" and isinstance(v, str):
            try:
                v = _RESPONSE[v.lower()]
            except KeyError:
                raise InvalidArgumentError("response = %r: expected auto, held or fit" % v) \
                    from None
        if k == "refine_sun":
            if isinstance(v, str):
                try:
                    v = _REFINE_SUN[v.lower()]
                except KeyError:
                    raise InvalidArgumentError("refine_sun = %r: expected off, full or azimuth (or a "
                                               "bool: True = full)" % v) from None
            elif isinstance(v, (bool, np.bool_)):
                v = N.REFINE_SUN_FULL if v else N.REFINE_SUN_OFF
        if k == "luminance_weights":
            v = (ctypes.c_double * 3)(*np.asarray(v, dtype=np.float64).reshape(3))
        elif k in _INT_OPTIONS:
            v = int(v)
        else:
            v = float(v)
        setattr(o, _OPTION_C_FIELDS.get(k, k), v)
    return o


def _run(fn, args, result, options, given_sun):
    status = N.LIB.function(fn)(*args)
    if status != N.AERIAL_OK:
        e = N.errors.from_status(status, N.last_error(), function=fn)
        if isinstance(e, NotConvergedError):
            e.result = EstimateResult.from_c(result, options, given_sun)
        raise e
    r = EstimateResult.from_c(result, options, given_sun)
    warn_poor_fit(r, fn, stacklevel=3)  # → the caller of estimate_turbidity*()
    return r


def estimate_turbidity(sky: ArrayLike, sun: DirectionLike, projection: ProjectionLike = None, *,
                       sky_mask: Optional[ArrayLike] = None,
                       transfer: Optional[TransferLike] = None,
                       camera_profile: CameraProfileLike = None,
                       **options: Any) -> EstimateResult:
    """Estimate T from a sky frame (uint8 sRGB or float32 linear, H×W×3|4) and the sun direction.

    projection: Projection / kind name / None (fisheye-equidistant of the frame's size).
    options: aerial_estimate_options fields (sample_count=, seed=, robust_mode=, refine_sun=,
    sky_model='preetham'|'hosek-wilkie', ground_albedo=, circumsolar_rad=, poor_fit_*=,
    response='auto'|'held'|'fit', response_exponent=, ...; see estimate_options()).
    camera_profile: a CameraProfile or a profile path (docs/camera_profile.md): the sampled pixels
    are linearised through it, its response replaces the fitted exponent, and with projection
    None its geometry (when it has one) is the projection.
    Raises NotConvergedError (with .result) when the solver gave up; warns PoorFitWarning (the
    reasons also in result.warnings) when the library flags the fit as poor. A float64 (or other
    non-float32) sky is converted to float32 (one copy); uint8/float32 are read in place.
    """
    check_keywords("estimate_turbidity", options, _OPTION_FIELDS,
                   ("sky", "sun", "projection", "sky_mask", "transfer", "camera_profile"))
    v = View(sky, "sky", transfer=transfer)
    profile = as_camera_profile(camera_profile)
    proj_ref = profile_projection_ref(projection, profile, v)
    o = _estimate_options(options)
    if profile is not None:
        o.camera_profile = profile.handle
    mask_view = None
    if sky_mask is not None:
        mask_view = View(sky_mask, "sky_mask", format="r8")
        o.sky_mask = mask_view.pointer
    r = N.defaults(N.EstimateResult_c, "aerial_estimate_result_defaults")
    sun_c = as_direction(sun, "sun")
    return _run("aerial_turbidity_estimate",
                (v.ref, proj_ref, sun_c, ctypes.byref(o), ctypes.byref(r)), r, o, sun_c)


def profile_projection_ref(projection: ProjectionLike, profile: Optional[CameraProfile],
                           view: Any) -> Any:
    """The projection argument of a frame call: NULL (the profile's geometry) when projection is
    None and the profile has a geometry, else the projection for the frame's size."""
    if projection is None and profile is not None and profile.has_geometry:
        return None
    return ctypes.byref(as_projection(projection, width=view.c.width, height=view.c.height))


def estimate_turbidity_samples(directions: ArrayLike, luminance: ArrayLike, sun: DirectionLike,
                               **options: Any) -> EstimateResult:
    """Estimate T from explicit samples: directions (N, 2) [zenith_rad, azimuth_rad] and
    relative luminances (N,), any positive scale. Options and warnings as estimate_turbidity()."""
    check_keywords("estimate_turbidity_samples", options, _OPTION_FIELDS,
                   ("directions", "luminance", "sun"))
    d = np.ascontiguousarray(directions, dtype=np.float64)
    lum = np.ascontiguousarray(luminance, dtype=np.float64).reshape(-1)
    if d.ndim != 2 or d.shape[1] != 2 or d.shape[0] != lum.shape[0]:
        raise InvalidArgumentError("directions: shape %s, expected (%d, 2) to match luminance"
                                   % (d.shape, lum.shape[0]))
    # aerial_direction is two doubles: a C-contiguous (N, 2) float64 array has its layout.
    dirs = d.ctypes.data_as(ctypes.POINTER(N.Direction_c)) if d.shape[0] else None
    o = _estimate_options(options)
    r = N.defaults(N.EstimateResult_c, "aerial_estimate_result_defaults")
    sun_c = as_direction(sun, "sun")
    return _run("aerial_turbidity_estimate_samples",
                (dirs, lum.ctypes.data_as(N.c_double_p) if lum.size else None, int(lum.shape[0]),
                 sun_c, ctypes.byref(o), ctypes.byref(r)), r, o, sun_c)


_SKY_MASK_FIELDS = ("dark_ratio", "foliage_ratio", "blue_ratio", "min_sky_fraction", "margin_px",
                    "min_elevation_rad", "luminance_weights")


def sky_mask(frames: Any, projection: ProjectionLike = None,
             transfer: Optional[TransferLike] = None, **options: Any) -> np.ndarray:
    """Occluder mask of a whole-sky camera (aerial_sky_mask_compute): a uint8 H×W array, 255
    where the frames see the sky and 0 where they do not (outside the view, below
    min_elevation_rad, dark occluders, vegetation). frames: one sky frame (H×W×3|4, uint8 sRGB or
    float32 linear) or a sequence of frames of one camera; a series keeps a pixel as sky when at
    least min_sky_fraction of the frames see it. For estimate_turbidity(sky_mask=...).
    options: dark_ratio, foliage_ratio, blue_ratio, min_sky_fraction, margin_px, min_elevation_rad,
    luminance_weights (aerial_sky_mask_options)."""
    check_keywords("sky_mask", options, _SKY_MASK_FIELDS, ("frames", "projection", "transfer"))
    if isinstance(frames, np.ndarray) and frames.ndim == 3:
        frames = [frames]
    views = [View(f, "frames[%d]" % i, transfer=transfer) for i, f in enumerate(frames)]
    if not views:
        raise InvalidArgumentError("frames is empty: give at least one sky frame")
    c_views = (N.ImageView_c * len(views))(*[v.c for v in views])
    proj = as_projection(projection, width=views[0].c.width, height=views[0].c.height)
    o = N.defaults(N.SkyMaskOptions_c, "aerial_sky_mask_options_defaults")
    for name, value in options.items():
        if name == "luminance_weights":
            w = [float(x) for x in value]
            if len(w) != 3:
                raise InvalidArgumentError("luminance_weights: expected 3 values, got %d" % len(w))
            o.luminance_weights[:] = w
        elif name == "margin_px":
            o.margin_px = N.check_int(value, ctypes.c_int32, name)
        else:
            setattr(o, name, float(value))
    out = np.zeros((views[0].c.height, views[0].c.width), dtype=np.uint8)
    m = View(out, "mask", format="r8", writable=True)
    N.call("aerial_sky_mask_compute", c_views, len(views), ctypes.byref(proj), ctypes.byref(o),
           m.ref)
    return out


def airlight_estimate(sky: ArrayLike, projection: ProjectionLike = None,
                      band_rad: float = float(np.radians(10.0)), percentile: float = 95.0,
                      transfer: Optional[TransferLike] = None) -> np.ndarray:
    """I∞,c: robust high percentile of the horizon band's sky pixels → np.array(3), linear RGB."""
    v = View(sky, "sky", transfer=transfer)
    proj = as_projection(projection, width=v.c.width, height=v.c.height)
    out = (ctypes.c_double * 3)()
    N.call("aerial_airlight_estimate", v.ref, ctypes.byref(proj), float(band_rad),
           float(percentile), out)
    return np.array(out[:])


def airlight_ring_estimate(sky: ArrayLike, ring_count: int, projection: ProjectionLike = None,
                           band_rad: float = float(np.radians(10.0)), percentile: float = 95.0,
                           transfer: Optional[TransferLike] = None) -> np.ndarray:
    """Per-azimuth airlight: (ring_count, 3) float32, sector k centred at azimuth 2πk/ring_count
    (the airlight_ring argument of apply/remove/transfer)."""
    v = View(sky, "sky", transfer=transfer)
    proj = as_projection(projection, width=v.c.width, height=v.c.height)
    out = np.zeros((max(int(ring_count), 1), 3), dtype=np.float32)
    N.call("aerial_airlight_ring_estimate", v.ref, ctypes.byref(proj), float(band_rad),
           float(percentile), int(ring_count), out.ctypes.data_as(ctypes.POINTER(ctypes.c_float)))
    return out


__all__ = ["EstimateResult", "airlight_estimate", "airlight_ring_estimate",
           "effective_turbidity_bounds", "estimate_options", "estimate_turbidity",
           "estimate_turbidity_samples"]
