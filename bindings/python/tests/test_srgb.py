"""aerial.srgb_to_linear / aerial.linear_to_srgb: the IEC 61966-2-1 curves, and
bit-for-bit the library's own 8-bit decode (its 256-entry table) and encode (its correctly
rounded writer), checked through image round trips."""

import numpy as np
import pytest

import aerial


def _formula_decode(v):
    v = np.asarray(v, dtype=np.float64)
    return np.where(v <= 0.04045, v / 12.92, ((v + 0.055) / 1.055) ** 2.4)


def _formula_encode(v):
    v = np.clip(np.asarray(v, dtype=np.float64), 0.0, 1.0)
    return np.where(v <= 0.0031308, 12.92 * v, 1.055 * v ** (1 / 2.4) - 0.055)


def test_formula_float():
    x = np.linspace(0.0, 1.0, 10001)
    np.testing.assert_allclose(aerial.srgb_to_linear(x), _formula_decode(x), rtol=1e-15, atol=0)
    np.testing.assert_allclose(aerial.linear_to_srgb(x), _formula_encode(x), rtol=1e-15, atol=0)
    np.testing.assert_allclose(aerial.linear_to_srgb(aerial.srgb_to_linear(x)), x, atol=1e-12)
    assert aerial.srgb_to_linear(x.astype(np.float32)).dtype == np.float32
    assert aerial.linear_to_srgb([0.0, 0.5]).dtype == np.float64
    assert aerial.srgb_to_linear(x, dtype=np.float32).dtype == np.float32
    # known points: the knee, mid-grey, the ends
    assert aerial.srgb_to_linear(0.04045) == pytest.approx(0.04045 / 12.92)
    assert aerial.srgb_to_linear(0.5) == pytest.approx(0.21404114, rel=1e-7)
    assert aerial.linear_to_srgb(0.18) == pytest.approx(0.46135613, rel=1e-7)
    assert aerial.srgb_to_linear(1.0) == 1.0 and aerial.linear_to_srgb(1.0) == 1.0


def test_encode_clamps_like_the_library():
    out = aerial.linear_to_srgb(np.array([-1.0, np.nan, 2.0, np.inf, -np.inf]))
    np.testing.assert_array_equal(out, [0.0, 0.0, 1.0, 1.0, 0.0])
    codes = aerial.linear_to_srgb(np.array([-1.0, np.nan, 2.0, np.inf, 0.0, 1.0]), dtype=np.uint8)
    np.testing.assert_array_equal(codes, [0, 0, 255, 255, 0, 255])


def test_uint8_decode_and_rounding():
    codes = np.arange(256, dtype=np.uint8)
    lin = aerial.srgb_to_linear(codes)
    assert lin.dtype == np.float32 and lin.shape == (256,)
    np.testing.assert_array_equal(lin, _formula_decode(codes / 255.0).astype(np.float32))
    # the exact decode of every code encodes back to the same code
    np.testing.assert_array_equal(aerial.linear_to_srgb(lin, dtype=np.uint8), codes)
    # and to the nearest code of the float encode
    x = np.random.default_rng(0).random(20000)
    c = aerial.linear_to_srgb(x, dtype=np.uint8).astype(int)
    assert np.abs(c - _formula_encode(x) * 255).max() <= 0.5 + 1e-6
    with pytest.raises(TypeError, match="srgb_to_linear"):
        aerial.srgb_to_linear(np.array(["a"]))


def _save_load(tmp_path, name, array):
    try:
        aerial.image_save(str(tmp_path / name), array)
        return aerial.image_load(str(tmp_path / name))
    except (aerial.UnsupportedError, aerial.SymbolNotAvailableError) as e:
        pytest.skip("image I/O not available: %s" % e)


def test_uint8_decode_matches_the_library(tmp_path):
    """The library decodes 8-bit sRGB (an RGB8 image saved as EXR) through its table: the same
    float32 values, bit for bit."""
    codes = np.repeat(np.arange(256, dtype=np.uint8).reshape(1, 256, 1), 3, axis=2)
    lin = _save_load(tmp_path, "codes.exr", codes)
    assert lin.dtype == np.float32
    np.testing.assert_array_equal(lin, aerial.srgb_to_linear(codes))


def test_uint8_encode_matches_the_library(tmp_path):
    """The library encodes float to 8-bit sRGB (a float32 image saved as PNG) exactly as
    linear_to_srgb(..., dtype=np.uint8), thresholds and their neighbours included."""
    from aerial.srgb import _ENCODE_UPPER
    rng = np.random.default_rng(1)
    t = _ENCODE_UPPER[:255]
    x = np.concatenate([rng.random(60000).astype(np.float32), t, np.nextafter(t, np.float32(0)),
                        np.nextafter(t, np.float32(2)),
                        np.array([0, 1, 1e-9, 0.5, 0.0031308, -1, 2], np.float32)])
    x = np.pad(x, (0, (-x.size) % 400)).reshape(-1, 400)
    img = np.repeat(x[..., None], 3, axis=2)
    back = _save_load(tmp_path, "enc.png", img)
    np.testing.assert_array_equal(back, aerial.linear_to_srgb(img, dtype=np.uint8))


def test_uint8_path_of_apply_agrees(tmp_path):
    """apply on an 8-bit sRGB image decodes with the same table: the float path on
    srgb_to_linear(u8), re-encoded with linear_to_srgb(..., dtype=np.uint8), gives the 8-bit
    path's codes within one code (its Γ comes from a LUT in both)."""
    rng = np.random.default_rng(2)
    u8 = rng.integers(0, 256, (16, 16, 3), dtype=np.uint8)
    depth = np.full((16, 16), 3000.0, np.float32)
    out8 = aerial.apply(u8, depth, 2.5, (0.8, 0.85, 0.9))
    outf = aerial.apply(aerial.srgb_to_linear(u8), depth, 2.5, (0.8, 0.85, 0.9))
    diff = np.abs(out8.astype(int) - aerial.linear_to_srgb(outf, dtype=np.uint8).astype(int))
    assert diff.max() <= 1
