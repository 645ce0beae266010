"""Video: the turbidity tracker (aerial_tracker_*) and frame sources (aerial_video_*).

The frame loop: the result carries the atmosphere and the filtered airlight, which go straight
into the LUT and apply:

    with aerial.Tracker(observer_height_m=250.0) as tracker, \
            aerial.Video("frames/frame_*.png") as video:
        for k, frame in enumerate(video):
            r = tracker.update(frame, sun, k / (video.fps or 30.0))
            if r.lut_rebuilt:
                texels = aerial.lut(atmosphere=r.atmosphere)   # upload to the GPU
            hazy = aerial.apply(scene, depth, r.atmosphere, r.airlight_rgb)
"""

from __future__ import annotations

import ctypes
import threading
from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

from . import _native as N
from ._handle import NativeHandle
from .atmosphere import Atmosphere, model_from_name
from .context import Context, context_for
from .errors import InvalidArgumentError
from ._keywords import check_keywords
from ._types import ArrayLike, PathLike
from .estimate import _OPTION_FIELDS, EstimateResult, _estimate_options, warn_poor_fit
from .images import OwnedImage, TransferLike, View
from .camera_profile import CameraProfileLike, as_camera_profile
from .estimate import profile_projection_ref
from .projection import ProjectionLike, as_projection
from .sky import DirectionLike, as_direction, sky_model_name

_TRACKER_FIELDS = ("process_noise_per_sqrt_s", "measurement_sigma_min", "sky_change_threshold",
                   "probe_count", "sun_change_rad", "max_skip_s", "lut_tolerance",
                   "lut_max_distance_m", "observer_height_m", "model", "reset_sigma",
                   "airlight_time_constant_s", "airlight_outlier_ratio")
_TRACKER_INT_FIELDS = ("probe_count", "model")
# keyword -> aerial_tracker_options field where they differ (model= as for Atmosphere)
_TRACKER_C_FIELDS = {"model": "scattering_model"}


def tracker_options(**options: Any) -> Any:
    """aerial_tracker_options from aerial_tracker_options_defaults() with keyword overrides
    (model may be a name: 'morales2014' | 'zhao' | 'preetham1999')."""
    check_keywords("tracker_options", options, _TRACKER_FIELDS)
    return _tracker_options(options)


def _tracker_options(options: dict) -> Any:
    o = N.defaults(N.TrackerOptions_c, "aerial_tracker_options_defaults")
    for k, v in options.items():
        if v is None:
            continue
        if k == "model" and isinstance(v, str):
            v = model_from_name(v)
        setattr(o, _TRACKER_C_FIELDS.get(k, k), int(v) if k in _TRACKER_INT_FIELDS else float(v))
    return o


@dataclass
class TrackerResult:
    """One aerial_tracker_update(): the filtered T and what to do with the LUT.

    The filter runs on the estimates' attenuation_turbidity (the T that drives Γ), whatever the
    sky model: turbidity (= attenuation_turbidity) and its σ are the filtered values. estimate is
    this frame's EstimateResult when the frame was estimated, else None (skipped because the sky
    and sun did not change, or no usable sky in the frame).

    The frame loop's inputs: atmosphere (an Atmosphere: the filtered T, the tracker's
    observer_height_m and model) to pass as is to aerial.lut() when lut_rebuilt and to
    aerial.apply(); sky_model ('preetham' | 'hosek-wilkie') of the estimate the filter last took;
    airlight_rgb, the filtered airlight I∞ (3 floats, linear RGB in the frame's scale: 0–1 for
    uint8 frames) for apply's airlight_rgb, None until a frame's horizon band has been measured
    (airlight_valid). The airlight is filtered with time constant airlight_time_constant_s and
    held on frames without a usable sky.

    measurement_held: this frame's estimate jumped more than reset_sigma from the filtered T and
    was held, not fused (one bad frame never moves the state); filter_restarted: the next frame
    agreed with a held jump and the filter restarted at it (a real change costs one frame)."""
    turbidity: float
    turbidity_sigma: float
    estimated: bool
    sky_changed: bool
    lut_rebuilt: bool
    lut_turbidity: float
    estimate: Optional[EstimateResult] = None
    attenuation_turbidity: float = 0.0
    attenuation_turbidity_sigma: float = 0.0
    atmosphere: Optional[Atmosphere] = None
    sky_model: Optional[str] = None
    airlight_valid: bool = False
    airlight_rgb: Optional[np.ndarray] = None
    measurement_held: bool = False
    filter_restarted: bool = False

    @classmethod
    def from_c(cls, r: Any, estimate: Any, atmosphere: Any, options: Any = None,
               given_sun: Any = None) -> "TrackerResult":
        """From aerial_tracker_update's result and estimate and aerial_tracker_atmosphere's."""
        a = atmosphere
        return cls(r.turbidity, r.turbidity_sigma, bool(r.estimated), bool(r.sky_changed),
                   bool(r.lut_rebuilt), r.lut_turbidity,
                   EstimateResult.from_c(estimate, options, given_sun) if r.estimated else None,
                   r.attenuation_turbidity, r.attenuation_turbidity_sigma,
                   Atmosphere(a.turbidity, a.observer_height_m, a.scattering_model),
                   sky_model_name(r.sky_model), bool(r.airlight_valid),
                   np.array(r.airlight_rgb[:]) if r.airlight_valid else None,
                   bool(r.measurement_held), bool(r.filter_restarted))


class Tracker(NativeHandle):
    """Tracks T over a video: a scalar Kalman filter over per-frame estimates that skips frames
    whose sky and sun did not change and says when the attenuation LUT must be refilled.

    context: a Context whose camera response the tracker copies (None: a temporary context with
    `camera`, default "srgb"). options: aerial_tracker_options fields (process_noise_per_sqrt_s=,
    probe_count=, max_skip_s=, lut_tolerance=, observer_height_m=, model= (the atmosphere it
    reports; the C field scattering_model), airlight_time_constant_s=, airlight_outlier_ratio=,
    ...). Use as a context manager, or call close(). The C tracker takes one call at a time
    (AERIAL_ERROR_BUSY otherwise): this wrapper serialises update() and close() with a lock, so
    threads may share it.
    """

    _destroy = "aerial_tracker_destroy"
    _label = "tracker"

    def __init__(self, context: Optional[Context] = None, *, camera: Any = None,
                 camera_profile: CameraProfileLike = None, **options: Any) -> None:
        check_keywords("Tracker", options, _TRACKER_FIELDS,
                       ("context", "camera", "camera_profile"))
        o = _tracker_options(options)
        # the tracker keeps its own copy of the profile (frames without one in update() use it)
        profile = as_camera_profile(camera_profile)
        self._profile_geometry = profile is not None and profile.has_geometry
        if profile is not None:
            o.camera_profile = profile.handle
        handle = ctypes.c_void_p()
        with context_for(context, camera) as ctx:
            N.call("aerial_tracker_create", ctx.handle, ctypes.byref(o), ctypes.byref(handle))
        self._handle = handle
        self._lock = threading.Lock()
        self.options = o

    def close(self) -> None:
        """Destroy the tracker, after an update() running on another thread has returned."""
        lock = getattr(self, "_lock", None)  # None when __init__ failed before it
        if lock is None:
            NativeHandle.close(self)
            return
        with lock:
            NativeHandle.close(self)

    def update(self, frame: ArrayLike, sun: DirectionLike, time_s: float,
               projection: ProjectionLike = None, *, sky_mask: Optional[ArrayLike] = None,
               transfer: Optional[TransferLike] = None, camera_profile: CameraProfileLike = None,
               **estimate_opts: Any) -> TrackerResult:
        """Feed one frame (uint8 sRGB or float32 linear, H×W×3|4) taken at time_s (seconds,
        non-decreasing) with the sun direction → TrackerResult.

        projection: as for estimate_turbidity (None: the camera profile's geometry, this call's or
        the tracker's, else fisheye-equidistant of the frame's size). camera_profile: as for
        estimate_turbidity; None: the tracker's (Tracker(camera_profile=...)), if any.
        estimate_opts: aerial_estimate_options fields (sample_count=, seed=, robust_mode=,
        sky_model='preetham'|'hosek-wilkie', ground_albedo=, response='auto'|'held'|'fit',
        response_exponent=, ...; see estimate_options()). Raises NoDataError until a
        first frame with a usable sky; InvalidArgumentError when time_s decreases. A frame whose
        estimate is flagged poor warns PoorFitWarning (reasons in result.estimate.warnings).
        """
        check_keywords("Tracker.update", estimate_opts, _OPTION_FIELDS,
                       ("frame", "sun", "time_s", "projection", "sky_mask", "transfer",
                        "camera_profile"))
        v = View(frame, "frame", transfer=transfer)
        profile = as_camera_profile(camera_profile)
        if projection is None and profile is None and self._profile_geometry:
            proj_ref = None  # the tracker's profile's geometry
        else:
            proj_ref = profile_projection_ref(projection, profile, v)
        o = _estimate_options(estimate_opts)
        if profile is not None:
            o.camera_profile = profile.handle
        mask_view = None  # a local: keeps the mask's array alive during the call
        if sky_mask is not None:
            mask_view = View(sky_mask, "sky_mask", format="r8")
            o.sky_mask = mask_view.pointer
        r = N.defaults(N.TrackerResult_c, "aerial_tracker_result_defaults")
        e = N.defaults(N.EstimateResult_c, "aerial_estimate_result_defaults")
        a = N.defaults(N.Atmosphere_c, "aerial_atmosphere_defaults")
        sun_c = as_direction(sun, "sun")
        with self._lock:
            N.call("aerial_tracker_update", self.handle, v.ref, proj_ref, sun_c,
                   float(time_s), ctypes.byref(o), ctypes.byref(r), ctypes.byref(e))
            N.call("aerial_tracker_atmosphere", self.handle, ctypes.byref(a))
        result = TrackerResult.from_c(r, e, a, o, sun_c)
        warn_poor_fit(result.estimate, "aerial_tracker_update", stacklevel=2)
        return result


class Video(NativeHandle):
    """Frames from a video file (OpenCV videoio; uint8 RGB frames) or an image sequence given
    as a glob pattern with *, ? or [...] (e.g. "frames/frame_*.png"; expanded and sorted; each
    file loaded as image_load() does: uint8 sRGB for PNG/JPEG, float32 linear for EXR). A source
    that names an existing file is that file ("clip[1].avi" is never clip1.avi).

    Iterating yields numpy arrays (each owns its decoded frame); `transfer` is the last frame's transfer ('srgb' or
    'linear'); `fps` is the file's frame rate, 0.0 when unknown (image sequences). Raises
    AerialIOError for a file that cannot be opened, NotFoundError for a pattern that matches
    nothing, ParseError for a file OpenCV cannot decode.
    """

    _destroy = "aerial_video_destroy"
    _label = "video"

    def __init__(self, source: PathLike, context: Optional[Context] = None) -> None:
        handle = ctypes.c_void_p()
        # image-sequence frames bounded by the context's max_image_pixels (None: the default)
        N.call("aerial_video_open", context.handle if context is not None else None,
               N.encode(source, "source"), ctypes.byref(handle))
        self._handle = handle
        self._lock = threading.Lock()  # one call at a time on the C video (read, fps, close)
        self.source = source
        self.transfer = None

    def close(self) -> None:
        lock = getattr(self, "_lock", None)
        if lock is None:
            NativeHandle.close(self)
            return
        with lock:
            NativeHandle.close(self)

    @property
    def fps(self) -> float:
        f = ctypes.c_double()
        with self._lock:
            N.call("aerial_video_fps", self.handle, ctypes.byref(f))
        return f.value

    def read(self) -> Optional[np.ndarray]:
        """The next frame as a numpy array, or None at the end."""
        handle = ctypes.c_void_p()
        has = ctypes.c_int32()
        with self._lock:
            N.call("aerial_video_read", self.handle, ctypes.byref(handle), ctypes.byref(has))
        if not has.value:
            return None
        frame = OwnedImage(handle)  # the frame's pixels, viewed without a copy
        self.transfer = frame.transfer
        return frame.array()

    def __iter__(self) -> "Video":
        return self

    def __next__(self) -> np.ndarray:
        a = self.read()
        if a is None:
            raise StopIteration
        return a



__all__ = ["Tracker", "TrackerResult", "Video", "tracker_options"]
