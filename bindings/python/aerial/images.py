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
from ._handle import NativeHandle
from ._types import PathLike
from .errors import InvalidArgumentError

FormatLike = Union[str, int]
TransferLike = Union[str, int]

_FORMAT_NAMES = {"rgb8": N.PIXEL_FORMAT_RGB8, "rgba8": N.PIXEL_FORMAT_RGBA8, "bgr8": N.PIXEL_FORMAT_BGR8,
                 "rgb32f": N.PIXEL_FORMAT_RGB32F, "rgba32f": N.PIXEL_FORMAT_RGBA32F, "r32f": N.PIXEL_FORMAT_R32F,
                 "r8": N.PIXEL_FORMAT_R8}
_FORMAT_LAYOUT = {N.PIXEL_FORMAT_RGB8: (np.uint8, 3), N.PIXEL_FORMAT_RGBA8: (np.uint8, 4),
                  N.PIXEL_FORMAT_BGR8: (np.uint8, 3), N.PIXEL_FORMAT_RGB32F: (np.float32, 3),
                  N.PIXEL_FORMAT_RGBA32F: (np.float32, 4), N.PIXEL_FORMAT_R32F: (np.float32, 1),
                  N.PIXEL_FORMAT_R8: (np.uint8, 1)}


def _transfer_code(transfer: Optional[TransferLike], fmt: int) -> int:
    if transfer is None:
        return N.TRANSFER_FUNCTION_SRGB if fmt in (N.PIXEL_FORMAT_RGB8, N.PIXEL_FORMAT_RGBA8, N.PIXEL_FORMAT_BGR8) \
            else N.TRANSFER_FUNCTION_LINEAR
    if isinstance(transfer, str):
        t = transfer.lower()
        if t == "srgb":
            return N.TRANSFER_FUNCTION_SRGB
        if t == "linear":
            return N.TRANSFER_FUNCTION_LINEAR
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
        fmt = {1: N.PIXEL_FORMAT_R8, 3: N.PIXEL_FORMAT_RGB8, 4: N.PIXEL_FORMAT_RGBA8}.get(channels)
    elif a.dtype == np.float32 or (convert and _convertible(a.dtype, np.float32)):
        fmt = {1: N.PIXEL_FORMAT_R32F, 3: N.PIXEL_FORMAT_RGB32F, 4: N.PIXEL_FORMAT_RGBA32F}.get(channels)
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
        if a.size == 0:
            raise InvalidArgumentError("%s: empty image (%d×%d, shape %s): expected at least 1×1 "
                                       "pixels" % (name, a.shape[1], a.shape[0], a.shape))
        itemsize = a.dtype.itemsize
        bpp = itemsize * channels
        if not _rows_compatible(a, bpp, itemsize):
            if writable:
                raise InvalidArgumentError(
                    "%s: output array rows are not contiguous (strides %s); pass a C-contiguous array"
                    % (name, a.strides))
            a = np.ascontiguousarray(a)
        if writable and not a.flags.writeable:
            raise InvalidArgumentError("%s: the output array is read-only" % name)
        self.array = a
        self.c = N.ImageView_c()
        self.c.data = a.ctypes.data
        self.c.height = a.shape[0]
        self.c.width = a.shape[1]
        self.c.stride_bytes = a.strides[0]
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


class OwnedImage(NativeHandle):
    """An aerial_image the library allocated (load, create, a video frame, a capture): it owns its
    pixels and is released by aerial_image_destroy (close(), a `with` block, or garbage
    collection). array() views its pixels as a numpy array without a copy; the image stays alive
    while any such array does (close() then releases it when the last one goes)."""

    _destroy = "aerial_image_destroy"
    _label = "image"

    def __init__(self, handle: Any) -> None:
        self._handle = handle
        self._arrays = 0  # live arrays over the pixels
        self._closing = False

    def close(self) -> None:
        self._closing = True
        if self._arrays == 0:
            NativeHandle.close(self)

    def _array_gone(self) -> None:
        self._arrays -= 1
        if self._arrays == 0 and self._closing:
            NativeHandle.close(self)

    def view(self) -> Any:
        """The image's aerial_image_view (aerial_image_borrow), valid while the image lives."""
        v = N.ImageView_c()
        N.call("aerial_image_borrow", self.handle, ctypes.byref(v))
        return v

    @property
    def transfer(self) -> str:
        return "srgb" if self.view().transfer == N.TRANSFER_FUNCTION_SRGB else "linear"

    @property
    def format(self) -> int:
        return self.view().format

    def array(self) -> np.ndarray:
        """A numpy array over the pixels (no copy); it keeps this image alive."""
        v = self.view()
        dtype, channels = _FORMAT_LAYOUT[v.format]
        itemsize = np.dtype(dtype).itemsize
        row_bytes = v.width * channels * itemsize
        buf = (ctypes.c_uint8 * (v.stride_bytes * (v.height - 1) + row_bytes)).from_address(v.data)
        # the buffer holds the image: released when the last array over it goes
        self._arrays += 1
        self._closing = True
        weakref.finalize(buf, OwnedImage._array_gone, self)
        if channels == 1:
            shape, strides = (v.height, v.width), (v.stride_bytes, itemsize)
        else:
            shape = (v.height, v.width, channels)
            strides = (v.stride_bytes, channels * itemsize, itemsize)
        return np.ndarray(shape, dtype=dtype, buffer=buf, strides=strides)


def _owned(call_name: str, *args: Any) -> OwnedImage:
    """Call a function whose last argument is aerial_image** and wrap the new image."""
    handle = ctypes.c_void_p()
    N.call(call_name, *args, ctypes.byref(handle))
    return OwnedImage(handle)


def image_load(path: PathLike, return_transfer: bool = False, *, context: Any = None
               ) -> Union[np.ndarray, Tuple[np.ndarray, str]]:
    """Load PNG/JPEG (→ uint8, sRGB) or EXR (→ float32, linear) into a numpy array.

    The array owns the pixels the decoder wrote (no copy; freed with the array). The size the
    file declares is checked against the pixel limit before anything is allocated: the
    context's (Context(max_image_pixels=...)) when `context` is given, else the default
    (DEFAULT_MAX_IMAGE_PIXELS)."""
    image = _owned("aerial_image_load", context.handle if context is not None else None,
                   N.encode(path, "path"))
    transfer = image.transfer
    a = image.array()
    return (a, transfer) if return_transfer else a


EXR_COMPRESSIONS = ("none", "rle", "zips", "zip", "piz")  # aerial_exr_compression by value


def image_save_options(exr_compression: Union[str, int, None] = None,
                       png_level: Optional[int] = None, jpeg_quality: Optional[int] = None,
                       thread_count: Optional[int] = None) -> Any:
    """aerial_image_save_options from its defaults (EXR ZIP, PNG level 1, JPEG 95, all cores)
    with the given fields changed; exr_compression may be a name ('none', 'rle', 'zips', 'zip',
    'piz')."""
    o = N.defaults(N.ImageSaveOptions_c, "aerial_image_save_options_defaults")
    if exr_compression is not None:
        if isinstance(exr_compression, str):
            code = ctypes.c_int32()
            N.call("aerial_exr_compression_from_name", N.encode(exr_compression, "exr_compression"),
                   ctypes.byref(code))
            exr_compression = code.value
        o.exr_compression = N.check_int(exr_compression, ctypes.c_int32, "exr_compression")
    for name, value in (("png_level", png_level), ("jpeg_quality", jpeg_quality),
                        ("thread_count", thread_count)):
        if value is not None:
            setattr(o, name, N.check_int(value, ctypes.c_int32, name))
    return o


def image_save(path: PathLike, array: ArrayLike,
               transfer: Optional[TransferLike] = None, format: Optional[FormatLike] = None, *,
               exr_compression: Union[str, int, None] = None, png_level: Optional[int] = None,
               jpeg_quality: Optional[int] = None, thread_count: Optional[int] = None) -> None:
    """Save an array: PNG/JPEG or EXR by the path's extension, with the encoders' settings
    (image_save_options; None: the defaults)."""
    v = View(array, "image", format=format, transfer=transfer)
    o = image_save_options(exr_compression, png_level, jpeg_quality, thread_count)
    N.call("aerial_image_save", N.encode(path, "path"), v.ref, ctypes.byref(o))


DEFAULT_MAX_IMAGE_PIXELS = 134217728  # AERIAL_DEFAULT_MAX_IMAGE_PIXELS


def image_create(width: int, height: int, format: FormatLike,
                 transfer: Optional[TransferLike] = None) -> np.ndarray:
    """A zeroed image allocated by the library (aerial_image_create), as a numpy array that keeps
    it alive (mainly for tests)."""
    fmt = format_of(None, format) if isinstance(format, str) else int(format)
    return _owned("aerial_image_create", int(width), int(height), fmt,
                  _transfer_code(transfer, fmt)).array()


# ------------------------------------------------------------------------------------------------
# Camera capture (libcamera; optional at build time)
# ------------------------------------------------------------------------------------------------
def capture_available() -> bool:
    """True when libaerial was built with libcamera."""
    return bool(N.call_value("aerial_capture_available"))


def capture_cameras() -> List[str]:
    """libcamera ids of the cameras present (UnsupportedError when built without libcamera)."""
    n = ctypes.c_int64()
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
    image = _owned("aerial_capture_frame", int(index), int(timeout_ms))
    fmt = image.format
    name = {N.PIXEL_FORMAT_RGB8: "rgb8", N.PIXEL_FORMAT_BGR8: "bgr8"}.get(fmt, str(fmt))
    return image.array(), name
