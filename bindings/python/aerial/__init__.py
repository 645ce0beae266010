"""aerial — turbidity-based aerial perspective for outdoor mixed reality (Python binding).

A ctypes binding of libaerial's C ABI (capi/include/aerial/aerial.h), numpy arrays in and out.
The library is found through $AERIAL_LIBRARY (a file or a directory), next to this package, or in
the source tree's build*/ directories (the most recently built first). Functions the loaded
library does not export raise SymbolNotAvailableError when called; `has_symbol()` asks first.

    import aerial
    with aerial.Context(camera="canon-eos-5d-mark-ii") as ctx:
        gamma = aerial.attenuation([0, 1000, 10000], turbidity=3.0, context=ctx)   # (3, 3)
"""

from . import _native
from ._native import has_symbol, library_path, status_name
from .errors import (AerialError, AerialIOError, BufferTooSmallError, InternalError,
                     InvalidArgumentError, LibraryNotFoundError, NoDataError, NotConvergedError,
                     NotFoundError, OutOfDomainError, OutOfMemoryError, ParseError,
                     SymbolNotAvailableError, UnsupportedError)
from .atmosphere import (Atmosphere, model_from_name, model_name, scattering_coefficients,
                         turbidity_from_visibility, visibility, weather_class, weather_class_name)
from .context import CameraInfo, Context, cameras
from .attenuation import (LutDesc, attenuation, attenuation_reference, lut, lut_layout_from_name,
                          lut_layout_name, lut_params_to_uv, lut_size_bytes, lut_texel_to_params,
                          lut_write_exr, write_exr)
from .images import (capture_available, capture_cameras, capture_frame, image_allocate,
                     image_load, image_save, pixel_format_bytes)
from .sky import Direction, luminance_ratio, sky_render, xyY, zenith_xyY
from .sky import luminance_ratio as sky_luminance_ratio
from .sky import xyY as sky_xyY
from .sky import zenith_xyY as sky_zenith_xyY
from .projection import Projection, projection_from_name, projection_name
from .sun import SunPosition, parse_utc, sun_detect, sun_position
from .estimate import (EstimateResult, airlight_estimate, airlight_ring_estimate, estimate_options, estimate_turbidity,
                       estimate_turbidity_samples)
from .render import RenderReport, apply, remove, transfer
from .tracker import Tracker, TrackerResult, Video, tracker_options

IOError = AerialIOError  # noqa: A001 — aerial.IOError reads naturally; it is also an OSError

# Header constants
EXPECTED_ABI_VERSION = _native.EXPECTED_ABI_VERSION
LUT_TURBIDITY_EPSILON = _native.LUT_TURBIDITY_EPSILON
SKY_TURBIDITY_MIN = _native.SKY_TURBIDITY_MIN
SKY_TURBIDITY_MAX = _native.SKY_TURBIDITY_MAX
MODELS = ("morales2014", "zhao", "preetham1999")


def version():
    """'MAJOR.MINOR.PATCH' of the loaded library."""
    return _native.decode(_native.call_value("aerial_version_string"))


def abi_version():
    """AERIAL_ABI_VERSION of the loaded library."""
    return int(_native.call_value("aerial_abi_version"))


def last_error():
    """aerial_last_error() of this thread."""
    return _native.last_error()


__version__ = "0.1.0"
