"""aerial — turbidity-based aerial perspective for outdoor mixed reality (Python binding).

A ctypes binding of libaerial's C ABI (capi/include/aerial/aerial.h), numpy arrays in and out.
The library is found through $AERIAL_LIBRARY (a file or a directory), next to this package, or in
the source tree's build*/ directories (the most recently built first). Functions the loaded
library does not export raise SymbolNotAvailableError when called; `has_symbol()` asks first.

    import aerial
    with aerial.Context(camera="canon-eos-5d-mark-ii") as ctx:
        gamma = aerial.attenuation([0, 1000, 10000], turbidity=3.0, context=ctx)   # (3, 3)

Arrays: numpy's default float64 (and lists, other dtypes, non-contiguous views) are accepted
wherever float32 images, depths or arrays are read; they are converted once (a copy), while
C-contiguous uint8/float32 arrays are used in place. `out=` arrays are never converted. The
package is typed (PEP 561: py.typed); `__all__` lists the public names.
"""

from . import _native
from ._native import has_symbol, library_path, status_name
from .errors import (AerialError, AerialIOError, BufferTooSmallError, BusyError, InternalError,
                     InvalidArgumentError, LibraryNotFoundError, NoDataError, NotConvergedError,
                     NotFoundError, OutOfDomainError, OutOfMemoryError, ParseError,
                     PoorFitWarning, SymbolNotAvailableError, UnsupportedError)
from .atmosphere import (Atmosphere, model_from_name, model_name, scattering_coefficients,
                         turbidity_from_visibility, visibility, weather_class, weather_class_name)
from .context import CameraInfo, Context, cameras
from .attenuation import (LutDesc, attenuation, attenuation_reference, lut, lut_layout_from_name,
                          lut_layout_name, lut_params_to_uv, lut_size_bytes, lut_texel_to_params,
                          lut_write_exr, write_exr)
from .images import (DEFAULT_MAX_IMAGE_PIXELS, EXR_COMPRESSIONS, OwnedImage, capture_available,
                     capture_cameras, capture_frame, image_create, image_load, image_save,
                     image_save_options, pixel_format_bytes)
from .sky import (SKY_MODELS, Direction, attenuation_turbidity_of_hosek_wilkie, hosek_wilkie_xyz,
                  luminance_ratio, sky_model_from, sky_model_name, sky_render, xyY, zenith_xyY)
from .sky import hosek_wilkie_xyz as sky_hosek_wilkie_xyz
from .sky import luminance_ratio as sky_luminance_ratio
from .sky import xyY as sky_xyY
from .sky import zenith_xyY as sky_zenith_xyY
from .projection import Projection, projection_from_name, projection_name
from .sun import SunPosition, parse_utc, sun_detect, sun_position
from .estimate import (EstimateResult, airlight_estimate, airlight_ring_estimate,
                       effective_turbidity_bounds, estimate_options, estimate_turbidity,
                       estimate_turbidity_samples, sky_mask)
from .render import RenderReport, apply, remove, transfer
from .tracker import Tracker, TrackerResult, Video, tracker_options
from .camera_profile import CameraProfile
from .plot import plot_fit, fit_samples
from .srgb import linear_to_srgb, srgb_to_linear

IOError = AerialIOError  # noqa: A001 — aerial.IOError reads naturally; it is also an OSError

# Header constants
EXPECTED_ABI_VERSION = _native.EXPECTED_ABI_VERSION
LUT_TURBIDITY_EPSILON = _native.LUT_TURBIDITY_EPSILON
SKY_TURBIDITY_MIN = _native.SKY_TURBIDITY_MIN
SKY_TURBIDITY_MAX = _native.SKY_TURBIDITY_MAX
SKY_MODEL_PREETHAM = _native.SKY_MODEL_PREETHAM
SKY_MODEL_HOSEK_WILKIE = _native.SKY_MODEL_HOSEK_WILKIE
HOSEK_TURBIDITY_MIN = _native.HOSEK_TURBIDITY_MIN
HOSEK_TURBIDITY_MAX = _native.HOSEK_TURBIDITY_MAX
DEFAULT_GROUND_ALBEDO = _native.DEFAULT_GROUND_ALBEDO
ESTIMATE_RANSAC_SKIPPED = _native.ESTIMATE_RANSAC_SKIPPED
ESTIMATE_RANSAC_USED = _native.ESTIMATE_RANSAC_USED
ESTIMATE_SUN_REFINED = _native.ESTIMATE_SUN_REFINED
ESTIMATE_AT_BOUND = _native.ESTIMATE_AT_BOUND
ESTIMATE_AIRLIGHT_SET = _native.ESTIMATE_AIRLIGHT_SET
ESTIMATE_POOR_FIT = _native.ESTIMATE_POOR_FIT
ESTIMATE_HIGH_RESIDUAL = _native.ESTIMATE_HIGH_RESIDUAL
ESTIMATE_FEW_INLIERS = _native.ESTIMATE_FEW_INLIERS
ESTIMATE_SUN_MOVED = _native.ESTIMATE_SUN_MOVED
ESTIMATE_NO_STRUCTURE = _native.ESTIMATE_NO_STRUCTURE
ESTIMATE_RESPONSE_FITTED = _native.ESTIMATE_RESPONSE_FITTED
ESTIMATE_NOT_SEPARABLE = _native.ESTIMATE_NOT_SEPARABLE
ESTIMATE_NEAR_BOUND = _native.ESTIMATE_NEAR_BOUND
ESTIMATE_SUN_MISMATCH = _native.ESTIMATE_SUN_MISMATCH
RESPONSE_SEPARABLE_CORRELATION = _native.RESPONSE_SEPARABLE_CORRELATION
SUN_MISMATCH_COST_RATIO = _native.SUN_MISMATCH_COST_RATIO
MODELS = ("morales2014", "zhao", "preetham1999")


def version() -> str:
    """'MAJOR.MINOR.PATCH' of the loaded library."""
    return _native.decode(_native.call_value("aerial_version_string"))


def abi_version() -> int:
    """AERIAL_ABI_VERSION of the loaded library."""
    return int(_native.call_value("aerial_abi_version"))


def last_error() -> str:
    """aerial_last_error() of this thread."""
    return _native.last_error()


__version__ = "1.0.0"


# The public names: what `from aerial import *` binds. aerial.IOError (an alias of AerialIOError)
# is left out so that a star import never shadows the built-in IOError (= OSError).
__all__ = ["AerialError", "AerialIOError", "Atmosphere", "BufferTooSmallError", "BusyError",
           "CameraProfile",
           "CameraInfo",
           "Context", "DEFAULT_GROUND_ALBEDO", "DEFAULT_MAX_IMAGE_PIXELS", "Direction",
           "EXR_COMPRESSIONS",
           "ESTIMATE_AIRLIGHT_SET", "ESTIMATE_AT_BOUND", "ESTIMATE_FEW_INLIERS",
           "ESTIMATE_HIGH_RESIDUAL", "ESTIMATE_NEAR_BOUND", "ESTIMATE_NOT_SEPARABLE",
           "ESTIMATE_NO_STRUCTURE", "ESTIMATE_POOR_FIT", "ESTIMATE_RANSAC_SKIPPED",
           "ESTIMATE_RANSAC_USED", "ESTIMATE_RESPONSE_FITTED", "ESTIMATE_SUN_MISMATCH",
           "ESTIMATE_SUN_MOVED", "ESTIMATE_SUN_REFINED",
           "EXPECTED_ABI_VERSION", "EstimateResult", "HOSEK_TURBIDITY_MAX", "HOSEK_TURBIDITY_MIN",
           "InternalError", "InvalidArgumentError", "LUT_TURBIDITY_EPSILON",
           "LibraryNotFoundError", "LutDesc", "MODELS", "NoDataError", "NotConvergedError",
           "NotFoundError", "OutOfDomainError", "OutOfMemoryError", "ParseError",
           "OwnedImage", "PoorFitWarning", "Projection", "RESPONSE_SEPARABLE_CORRELATION",
           "RenderReport", "SKY_MODELS", "SKY_MODEL_HOSEK_WILKIE",
           "SKY_MODEL_PREETHAM", "SKY_TURBIDITY_MAX", "SKY_TURBIDITY_MIN",
           "SUN_MISMATCH_COST_RATIO", "SunPosition",
           "SymbolNotAvailableError", "Tracker", "TrackerResult", "UnsupportedError", "Video",
           "abi_version", "airlight_estimate", "airlight_ring_estimate", "apply", "attenuation",
           "attenuation_reference", "attenuation_turbidity_of_hosek_wilkie", "cameras",
           "capture_available", "capture_cameras", "capture_frame", "effective_turbidity_bounds",
           "estimate_options", "estimate_turbidity", "estimate_turbidity_samples", "fit_samples",
           "has_symbol", "hosek_wilkie_xyz", "image_create",
           "image_load", "image_save", "image_save_options", "last_error", "library_path", "linear_to_srgb",
           "luminance_ratio", "lut", "lut_layout_from_name", "lut_layout_name",
           "lut_params_to_uv", "lut_size_bytes", "lut_texel_to_params", "lut_write_exr",
           "model_from_name", "model_name", "parse_utc", "pixel_format_bytes", "plot_fit",
           "projection_from_name", "projection_name", "remove", "scattering_coefficients",
           "sky_hosek_wilkie_xyz", "sky_luminance_ratio",
           "sky_mask", "sky_model_from", "sky_model_name", "sky_render", "sky_xyY", "sky_zenith_xyY",
           "srgb_to_linear", "status_name", "sun_detect", "sun_position", "tracker_options",
           "transfer", "turbidity_from_visibility", "version", "visibility", "weather_class",
           "weather_class_name", "write_exr", "xyY", "zenith_xyY"]
