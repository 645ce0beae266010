"""numpy arrays ↔ aerial_image_view, and the library's image load/save helpers.

Mapping (no copy when the rows are laid out as the format needs: C-contiguous arrays, and also
row-strided views such as a crop `a[10:50, 20:80]`, whose row stride becomes stride_bytes):
    uint8   H×W×3 → RGB8 (sRGB unless transfer="linear"), H×W×4 → RGBA8, H×W → R8 (mask)
    float32 H×W×3 → RGB32F (linear), H×W×4 → RGBA32F, H×W → R32F (depth in metres / luminance)
BGR8 is chosen with format="bgr8" on a uint8 H×W×3 array.

Inputs that are not uint8/float32 numpy arrays — float64 (numpy's default), float16, integers,
bools, nested lists, Fortran-ordered or column-strided views — are accepted wherever a float32
image, depth or mask-free array is read: they are copied once, np.ascontiguousarray(x,
dtype=np.float32) (integers are linear values, not 8-bit codes: pass uint8 for sRGB codes), and the
result of apply/remove/transfer is then float32. Only uint8 and float32 arrays are used without a
copy. Output arrays (out=) are never converted: they must have the exact dtype.
"""

from __future__ import annotations

import ctypes
import weakref
from typing import Any, List, Optional, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike, DTypeLike

from . import _native as N
from ._types import PathLike
from .errors import InvalidArgumentError

FormatLike = Union[str, int]
TransferLike = Union[str, int]

_FORMAT_NAMES = {"rgb8": N.PIXEL_RGB8, "rgba8": N.PIXEL_RGBA8, "bgr8": N.PIXEL_BGR8,
                 "rgb32f": N.PIXEL_RGB32F, "rgba32f": N.PIXEL_RGBA32F, "r32f": N.PIXEL_R32F,
                 "r8": N.PIXEL_R8}
_FORMAT_LAYOUT = {N.PIXEL_RGB8: (np.uint8, 3), N.PIXEL_RGBA8: (np.uint8, 4),
                  N.PIXEL_BGR8: (np.uint8, 3), N.PIXEL_RGB32F: (np.float32, 3),
                  N.PIXEL_RGBA32F: (np.float32, 4), N.PIXEL_R32F: (np.float32, 1),
                  N.PIXEL_R8: (np.uint8, 1)}


def _transfer_code(transfer: Optional[TransferLike], fmt: int) -> int:
    if transfer is None:
        return N.TRANSFER_SRGB if fmt in (N.PIXEL_RGB8, N.PIXEL_RGBA8, N.PIXEL_BGR8) \
            else N.TRANSFER_LINEAR
    if isinstance(transfer, str):
        t = transfer.lower()
        if t == "srgb":
            return N.TRANSFER_SRGB
        if t == "linear":
            return N.TRANSFER_LINEAR
        raise InvalidArgumentError("transfer = %r: expected 'srgb' or 'linear'" % transfer)
    return int(transfer)


def _convertible(have: np.dtype, want: Any) -> bool:
    """May an input of dtype `have` be copied into `want` (float32: any real number or bool;
    uint8: only bool — other integers are not 8-bit codes by default)."""
    if np.dtype(want) == np.float32:
        return have.kind in "biuf"
    return have.kind == "b"


def format_of(array: Any, format: Optional[FormatLike] = None, convert: bool = False) -> int:
    """The aerial_pixel_format an array maps onto. convert=True: a dtype that converts to float32
    (float64, float16, integers other than uint8, bool) maps onto the float formats."""
    if format is not None:
        if isinstance(format, str):
            try:
                return _FORMAT_NAMES[format.lower()]
            except KeyError:
                raise InvalidArgumentError("format = %r: expected one of %s"
                                           % (format, ", ".join(_FORMAT_NAMES))) from None
        return int(format)
    a = array
    channels = 1 if a.ndim == 2 else (a.shape[2] if a.ndim == 3 else None)
    if a.dtype == np.uint8:
        fmt = {1: N.PIXEL_R8, 3: N.PIXEL_RGB8, 4: N.PIXEL_RGBA8}.get(channels)
    elif a.dtype == np.float32 or (convert and _convertible(a.dtype, np.float32)):
        fmt = {1: N.PIXEL_R32F, 3: N.PIXEL_RGB32F, 4: N.PIXEL_RGBA32F}.get(channels)
    else:
        fmt = None
    if fmt is None:
        raise InvalidArgumentError(
            "image of dtype %s and shape %s: expected uint8 or float arrays (float32, or anything "
            "that converts to it) of shape H×W, H×W×3 or H×W×4" % (a.dtype, a.shape))
    return fmt


def _rows_compatible(a: np.ndarray, bpp: int, itemsize: int) -> bool:
    """Pixels contiguous inside each row (so one stride_bytes describes the array)."""
    if a.ndim == 2:
        return a.strides[1] == itemsize and a.strides[0] >= a.shape[1] * bpp
    return (a.strides[2] == itemsize and a.strides[1] == a.shape[2] * itemsize
            and a.strides[0] >= a.shape[1] * bpp)


def output_array(out: Any, name: str = "out", dtype: Optional[DTypeLike] = None) -> np.ndarray:
    """Checks a caller's output array before the library writes into it (the one helper behind
    every out=): a numpy array (TypeError otherwise: bytes, lists and other buffers would be
    copied, or written behind Python's back), writable (ValueError: a read-only array, a
    np.frombuffer over bytes or a read-only np.memmap must never be written), of `dtype` when
    given (TypeError: the library would write its texels reinterpreted)."""
    if not isinstance(out, np.ndarray):
        raise TypeError("%s: expected a writable numpy array, got %s" % (name, type(out).__name__))
    if not out.flags.writeable:
        raise InvalidArgumentError("%s: the output array is read-only" % name)
    if dtype is not None and out.dtype != np.dtype(dtype):
        raise TypeError("%s: dtype %s, expected %s" % (name, out.dtype, np.dtype(dtype).name))
    return out


class View:
    """An aerial_image_view over a numpy array; keeps the array alive while the view is used.

    Input views (writable=False) take any array-like: a C-contiguous (or row-strided) uint8 or
    float32 array is used in place, with no copy; anything else that converts — float64 (numpy's
    default), float16, integers or bools (read as linear values), lists, Fortran-ordered or
    column-strided views — is copied once with np.ascontiguousarray(x, dtype=np.float32) (uint8 for
    the 8-bit formats: only uint8/bool arrays). Output views (writable=True) are never converted:
    they must be writable numpy arrays of the format's exact dtype (TypeError naming the argument).
    """

    def __init__(self, array: Any, name: str, format: Optional[FormatLike] = None,
                 transfer: Optional[TransferLike] = None, writable: bool = False) -> None:
        a = array
        if writable:
            output_array(a, name)
        if not isinstance(a, np.ndarray):
            if a is None:
                raise InvalidArgumentError("%s is None: expected a numpy array" % name)
            a = np.asarray(a)
        if writable and format is None and a.dtype not in (np.uint8, np.float32):
            raise TypeError("%s: dtype %s, expected uint8 or float32 (output arrays are never "
                            "converted)" % (name, a.dtype))
        fmt = format_of(a, format, convert=not writable)
        dtype, channels = _FORMAT_LAYOUT.get(fmt, (None, None))
        if dtype is None:
            raise InvalidArgumentError("%s: unknown pixel format %r" % (name, format))
        if a.dtype != dtype:
            if writable:
                raise TypeError("%s: dtype %s, expected %s (output arrays are never converted)"
                                % (name, a.dtype, np.dtype(dtype).name))
            if _convertible(a.dtype, dtype):
                a = np.ascontiguousarray(a, dtype=dtype)  # the one copy a conversion needs
        expected_ndim = 2 if channels == 1 else 3
        if a.dtype != dtype or a.ndim != expected_ndim or (channels > 1 and a.shape[2] != channels):
            raise InvalidArgumentError("%s: dtype %s shape %s does not fit format %d (%s, %d channels)"
                                       % (name, a.dtype, a.shape, fmt, np.dtype(dtype).name, channels))
        itemsize = a.dtype.itemsize
        bpp = itemsize * channels
        if not _rows_compatible(a, bpp, itemsize) or a.size == 0:
            if writable:
                raise InvalidArgumentError(
                    "%s: output array rows are not contiguous (strides %s); pass a C-contiguous array"
                    % (name, a.strides))
            a = np.ascontiguousarray(a)
        if writable and not a.flags.writeable:
            raise InvalidArgumentError("%s: the output array is read-only" % name)
        self.array = a
        self.c = N.ImageView_c()
        self.c.data = a.ctypes.data if a.size else None
        self.c.height = a.shape[0]
        self.c.width = a.shape[1]
        self.c.stride_bytes = a.strides[0] if a.size else 0
        self.c.format = fmt
        self.c.transfer = _transfer_code(transfer, fmt)

    @property
    def ref(self) -> Any:
        return ctypes.byref(self.c)

    @property
    def pointer(self) -> Any:
        return ctypes.pointer(self.c)


def view(array: Any, name: str = "image", format: Optional[FormatLike] = None,
         transfer: Optional[TransferLike] = None, writable: bool = False) -> View:
    return View(array, name, format=format, transfer=transfer, writable=writable)


def pixel_format_bytes(format: FormatLike) -> int:
    """Bytes per pixel of a format (int code or name); 0 for an unknown one."""
    if isinstance(format, str):
        format = format_of(None, format)
    return N.call_value("aerial_pixel_format_bytes", int(format))


def _free_view(data: int, width: int, height: int, stride_bytes: int, format: int,
               transfer: int) -> None:
    v = N.ImageView_c(data, width, height, stride_bytes, format, transfer)
    N.call("aerial_image_free", ctypes.byref(v))


def _array_from_view(v: Any) -> np.ndarray:
    """A numpy array over a library-allocated view, taking the pixels over without a copy: they
    are freed (aerial_image_free) when the last array that uses them goes. The caller must not
    free v itself."""
    dtype, channels = _FORMAT_LAYOUT[v.format]
    itemsize = np.dtype(dtype).itemsize
    row_bytes = v.width * channels * itemsize
    buf = (ctypes.c_uint8 * (v.stride_bytes * (v.height - 1) + row_bytes)).from_address(v.data)
    weakref.finalize(buf, _free_view, v.data, v.width, v.height, v.stride_bytes, v.format,
                     v.transfer)
    if channels == 1:
        shape, strides = (v.height, v.width), (v.stride_bytes, itemsize)
    else:
        shape = (v.height, v.width, channels)
        strides = (v.stride_bytes, channels * itemsize, itemsize)
    return np.ndarray(shape, dtype=dtype, buffer=buf, strides=strides)


def image_load(path: PathLike, return_transfer: bool = False, *, context: Any = None
               ) -> Union[np.ndarray, Tuple[np.ndarray, str]]:
    """Load PNG/JPEG (→ uint8, sRGB) or EXR (→ float32, linear) into a numpy array.

    The array owns the pixels the decoder wrote (no copy; freed with the array). The size the
    file declares is checked against the pixel limit before anything is allocated: the
    context's (Context(max_image_pixels=...)) when `context` is given, else the process-wide
    one (set_max_image_pixels)."""
    v = N.ImageView_c()
    if context is None:
        N.call("aerial_image_load", N.encode(path, "path"), ctypes.byref(v))
    else:
        N.call("aerial_context_image_load", context.handle, N.encode(path, "path"),
               ctypes.byref(v))
    transfer = "srgb" if v.transfer == N.TRANSFER_SRGB else "linear"
    try:
        a = _array_from_view(v)
    except BaseException:
        N.call("aerial_image_free", ctypes.byref(v))
        raise
    return (a, transfer) if return_transfer else a


def image_save(path: PathLike, array: ArrayLike,
               transfer: Optional[TransferLike] = None, format: Optional[FormatLike] = None) -> None:
    """Save an array: PNG/JPEG or EXR by the path's extension."""
    v = View(array, "image", format=format, transfer=transfer)
    N.call("aerial_image_save", N.encode(path, "path"), v.ref, None)  # NULL: default options


def set_max_image_pixels(max_pixels: int) -> None:
    """Pixel limit of the image decoders used without a context, process-wide
    (aerial_set_max_image_pixels): a file whose header declares more pixels is refused before
    anything is allocated. 0 restores the default, DEFAULT_MAX_IMAGE_PIXELS = 2**27. Loads
    through a context (image_load(..., context=ctx), Video(..., context=ctx)) use the context's
    own limit, Context(max_image_pixels=...)."""
    N.call("aerial_set_max_image_pixels", int(max_pixels))


def get_max_image_pixels() -> int:
    """The decoders' current pixel limit (see set_max_image_pixels)."""
    n = ctypes.c_int64()
    N.call("aerial_get_max_image_pixels", ctypes.byref(n))
    return n.value


DEFAULT_MAX_IMAGE_PIXELS = 134217728  # AERIAL_DEFAULT_MAX_IMAGE_PIXELS


def image_allocate(width: int, height: int, format: FormatLike,
                   transfer: Optional[TransferLike] = None) -> np.ndarray:
    """A zeroed image allocated by the library, as a numpy array that owns it (mainly for tests)."""
    fmt = format_of(None, format) if isinstance(format, str) else int(format)
    v = N.ImageView_c()
    N.call("aerial_image_allocate", int(width), int(height), fmt, _transfer_code(transfer, fmt),
           ctypes.byref(v))
    try:
        return _array_from_view(v)
    except BaseException:
        N.call("aerial_image_free", ctypes.byref(v))
        raise


# ------------------------------------------------------------------------------------------------
# Camera capture (libcamera; optional at build time)
# ------------------------------------------------------------------------------------------------
def capture_available() -> bool:
    """True when libaerial was built with libcamera."""
    return bool(N.call_value("aerial_capture_available"))


def capture_cameras() -> List[str]:
    """libcamera ids of the cameras present (UnsupportedError when built without libcamera)."""
    n = ctypes.c_int32()
    N.call("aerial_capture_camera_count", ctypes.byref(n))
    ids = []
    for i in range(n.value):
        buf = ctypes.create_string_buffer(512)
        N.call("aerial_capture_camera_id", i, buf, 512)
        ids.append(N.decode(buf.value))
    return ids


def capture_frame(index: int = 0, timeout_ms: int = 5000) -> Tuple[np.ndarray, str]:
    """One still frame from camera `index` → uint8 H×W×3 (RGB, or BGR as the library reports:
    returned as (array, format_name))."""
    v = N.ImageView_c()
    N.call("aerial_capture_frame", int(index), int(timeout_ms), ctypes.byref(v))
    name = {N.PIXEL_RGB8: "rgb8", N.PIXEL_BGR8: "bgr8"}.get(v.format, str(v.format))
    try:
        a = _array_from_view(v)
    except BaseException:
        N.call("aerial_image_free", ctypes.byref(v))
        raise
    return a, name
