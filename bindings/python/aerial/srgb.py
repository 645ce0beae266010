"""sRGB ↔ linear (IEC 61966-2-1), numpy-vectorised, matching the library's own 8-bit curves.

    linear = aerial.srgb_to_linear(png_uint8)                  # float32, the library's decode
    codes = aerial.linear_to_srgb(linear, dtype=np.uint8)      # the library's correctly rounded encode

The C ABI has no sRGB function: these reproduce core/common/srgb.{hpp,cpp} exactly. uint8 codes
decode through the same 256-entry float32 table (srgb_decode(c / 255) in double, rounded to
float32); the encode to uint8 picks code c when the float32 linear value lies in
[decode((c − ½)/255), decode((c + ½)/255)) — the code nearest in linear light's inverse, as the
library's 8-bit writers (PNG save, the 8-bit apply/remove/transfer/sky paths) do.
"""

from __future__ import annotations

from typing import Optional

import numpy as np
from numpy.typing import ArrayLike, DTypeLike

_A = 0.055
_DECODE_KNEE = 0.04045     # sRGB value below which the curve is linear
_ENCODE_KNEE = 0.0031308   # linear value below which the curve is linear


def _decode(v: np.ndarray) -> np.ndarray:
    """IEC 61966-2-1 decode in float64 (no clamping)."""
    return np.where(v <= _DECODE_KNEE, v / 12.92,
                    ((np.maximum(v, _DECODE_KNEE) + _A) / (1.0 + _A)) ** 2.4)


def _encode(v: np.ndarray) -> np.ndarray:
    """IEC 61966-2-1 encode in float64, clamped to [0, 1] (NaN → 0), as srgb_encode()."""
    e = np.where(v <= _ENCODE_KNEE, 12.92 * v,
                 (1.0 + _A) * np.maximum(v, _ENCODE_KNEE) ** (1.0 / 2.4) - _A)
    e = np.where(v > 0, e, 0.0)
    return np.where(v >= 1, 1.0, e)


# srgb_decode_table(): the 256 codes' linear values, float32.
_DECODE_U8 = _decode(np.arange(256, dtype=np.float64) / 255.0).astype(np.float32)
_DECODE_U8.flags.writeable = False
# srgb_encode_u8()'s thresholds: code c is chosen below _ENCODE_UPPER[c] (float32 compares).
_ENCODE_UPPER = np.append(_decode((np.arange(255, dtype=np.float64) + 0.5) / 255.0), 2.0) \
    .astype(np.float32)
_ENCODE_UPPER.flags.writeable = False


def _real(x: ArrayLike, function: str) -> np.ndarray:
    a = np.asarray(x)
    if a.dtype.kind not in "biuf":
        raise TypeError("%s: expected real numbers (a float or uint8 array), got dtype %s"
                        % (function, a.dtype))
    return a


def srgb_to_linear(x: ArrayLike, dtype: Optional[DTypeLike] = None) -> np.ndarray:
    """sRGB-encoded values → linear light (IEC 61966-2-1), element-wise, any shape.

    uint8 input is 8-bit codes: decoded code / 255 through the library's own table (float32,
    bit-identical to what libaerial uses when it reads an 8-bit sRGB image). Any other input
    (float arrays, lists, scalars, other integer types) is values in [0, 1], computed in float64
    (values outside [0, 1] follow the formula, no clamping). The result's dtype: `dtype` when
    given, else float32 for uint8 input, the input's float dtype, or float64.
    """
    a = _real(x, "srgb_to_linear")
    if a.dtype == np.uint8:
        out = _DECODE_U8[a]
        return out if dtype is None else out.astype(dtype)
    if dtype is None:
        dtype = a.dtype if a.dtype.kind == "f" else np.float64
    return _decode(a.astype(np.float64)).astype(dtype)


def linear_to_srgb(x: ArrayLike, dtype: Optional[DTypeLike] = None) -> np.ndarray:
    """Linear light → sRGB-encoded values (IEC 61966-2-1), element-wise, clamped to [0, 1]
    (NaN → 0), any shape.

    dtype=np.uint8: 8-bit codes, rounded exactly as the library's 8-bit writers round (the value
    is compared in float32 against the midpoints between codes in linear light). Otherwise float
    values in [0, 1]: of `dtype`, else of the input's float dtype, else float64.
    """
    a = _real(x, "linear_to_srgb")
    if dtype is not None and np.dtype(dtype) == np.uint8:
        f = a.astype(np.float32)
        codes = np.searchsorted(_ENCODE_UPPER, f, side="right")
        codes = np.where(f > 0, np.minimum(codes, 255), 0)
        return np.where(f >= 1, 255, codes).astype(np.uint8)
    if dtype is None:
        dtype = a.dtype if a.dtype.kind == "f" else np.float64
    return _encode(a.astype(np.float64)).astype(dtype)


__all__ = ["linear_to_srgb", "srgb_to_linear"]
