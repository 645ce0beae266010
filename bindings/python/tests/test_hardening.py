"""Hostile input through Python: read-only outputs, integer wrap-around and output dtypes, NUL
characters in paths."""

import os

import numpy as np
import pytest

import aerial
from aerial import _native as N


def _image(h=8, w=8):
    rng = np.random.default_rng(3)
    return rng.uniform(0.1, 0.9, (h, w, 3)).astype(np.float32)


def _depth(h=8, w=8):
    return np.full((h, w), 5000.0, dtype=np.float32)


# ---- out= never writes into read-only memory ---------------------------------------------
def test_apply_in_place_read_only_array_refused():
    img = _image()
    img.flags.writeable = False
    before = img.copy()
    with pytest.raises(ValueError, match="out"):
        aerial.apply(img, _depth(), turbidity=3, out=img)
    np.testing.assert_array_equal(img, before)


def test_apply_out_over_bytes_refused():
    src = _image()
    raw = bytes(src.tobytes())
    ro = np.frombuffer(raw, dtype=np.float32).reshape(src.shape)
    with pytest.raises(ValueError, match="out"):
        aerial.apply(ro, _depth(), turbidity=3, out=ro)
    assert raw == src.tobytes()
    with pytest.raises(TypeError, match="out"):
        aerial.apply(src, _depth(), turbidity=3, out=raw)
    assert raw == src.tobytes()


def test_apply_read_only_memmap_refused(tmp_path):
    path = tmp_path / "img.f32"
    _image().tofile(path)
    mm = np.memmap(path, dtype=np.float32, mode="r", shape=(8, 8, 3))
    with pytest.raises(ValueError, match="out"):
        aerial.apply(mm, _depth(), turbidity=3, out=mm)
    with pytest.raises(ValueError, match="out"):
        aerial.remove(mm, _depth(), turbidity=3, out=mm)
    with pytest.raises(ValueError, match="out"):
        aerial.transfer(mm, _depth(), 3, 6, out=mm)
    del mm
    np.testing.assert_array_equal(np.fromfile(path, dtype=np.float32).reshape(8, 8, 3), _image())


def test_sky_render_and_lut_out_read_only_refused():
    out = np.zeros((16, 16, 3), dtype=np.float32)
    out.flags.writeable = False
    with pytest.raises(ValueError, match="out"):
        aerial.sky_render(out=out)
    assert not out.any()
    with pytest.raises(TypeError, match="out"):
        aerial.sky_render(out=b"\0" * (16 * 16 * 3 * 4))
    lut = np.zeros((1, 64, 4), dtype=np.float32)
    lut.flags.writeable = False
    with pytest.raises(ValueError, match="out"):
        aerial.lut(width=64, out=lut)
    assert not lut.any()


# ---- integers never wrap, output dtypes are checked --------------------------------------
def test_lut_width_beyond_int32_refused():
    with pytest.raises(OverflowError, match="width"):
        aerial.lut(width=2**32 + 256)
    with pytest.raises(OverflowError, match="width"):
        aerial.lut_size_bytes(width=-(2**31) - 1)


def test_struct_int_fields_range_checked():
    with pytest.raises(OverflowError, match="probe_count"):
        aerial.tracker_options(probe_count=2**63 + 5)
    with pytest.raises(OverflowError, match="sample_count"):
        aerial.estimate_options(sample_count=2**63)
    with pytest.raises(OverflowError, match="seed"):
        aerial.estimate_options(seed=-1)
    with pytest.raises(OverflowError):
        aerial.Projection(width=2**33 + 16, height=16).to_c()


def test_function_int_arguments_range_checked():
    with pytest.raises(OverflowError, match="aerial_lut_layout_name"):
        aerial.lut_layout_name(2**32 + 1)


def test_lut_out_float64_refused():
    out = np.zeros((1, 64, 4), dtype=np.float64)
    with pytest.raises(TypeError, match="out.*float64"):
        aerial.lut(width=64, out=out)
    assert not out.any()
    good = np.zeros((1, 64, 4), dtype=np.float32)
    aerial.lut(width=64, out=good)
    assert good[0, 0, 0] == pytest.approx(1.0, abs=1e-3)


def test_lut_out_shape_checked_exactly():
    # a float32 array merely big enough, of another shape, was filled as if it were the LUT's
    for shape in [(1, 300, 4), (300, 4), (64, 4, 1), (1, 64, 3), (2, 64, 4), (1, 63, 4)]:
        out = np.zeros(shape, dtype=np.float32)
        with pytest.raises(ValueError, match=r"out: shape \(%s\), expected \(1, 64, 4\)"
                           % ", ".join(str(n) for n in shape)):
            aerial.lut(width=64, out=out)
        assert not out.any()
    out = np.zeros((8, 32, 4), dtype=np.float32)
    with pytest.raises(ValueError, match=r"expected \(4, 32, 4\)"):
        aerial.lut(layout="distance-turbidity", width=32, height=4, out=out)
    strided = np.zeros((1, 128, 4), dtype=np.float32)[:, ::2]
    with pytest.raises(ValueError, match="out.*C-contiguous"):
        aerial.lut(width=64, out=strided)
    with pytest.raises(TypeError, match="out.*float64.*float16"):
        aerial.lut(width=64, half=True, out=np.zeros((1, 64, 4)))
    good = np.zeros((4, 32, 4), dtype=np.float16)
    aerial.lut(layout="distance-turbidity", width=32, height=4, half=True, out=good)
    assert good[0, 0, 0] == pytest.approx(1.0, abs=1e-3)


# ---- a zero-size array is named as an empty image, not as a stride problem --------------------
@pytest.mark.parametrize("shape", [(0, 0, 3), (0, 8, 3), (8, 0, 3)])
def test_zero_size_arrays_named_empty(shape):
    h, w = shape[0], shape[1]
    empty = np.zeros(shape, dtype=np.float32)
    want = r"empty image \(%d×%d" % (w, h)
    with pytest.raises(ValueError, match=r"src: " + want):
        aerial.apply(empty, np.zeros((h, w), np.float32), turbidity=3)
    with pytest.raises(ValueError, match=r"out: " + want):
        aerial.apply(_image(), _depth(), turbidity=3, out=np.zeros(shape, np.float32))
    with pytest.raises(ValueError, match=r"out: " + want):
        aerial.sky_render(out=empty)
    with pytest.raises(ValueError, match=want):
        aerial.image_save("never-written.png", empty.astype(np.uint8))
    assert not os.path.exists("never-written.png")


# ---- a NUL in a path or name is refused, not cut short -----------------------------------
def test_nul_in_path_refused(tmp_path):
    img = (np.ones((4, 4, 3)) * 128).astype(np.uint8)
    target = tmp_path / "a.png"
    with pytest.raises(ValueError, match="path.*NUL"):
        aerial.image_save(str(target) + "\0.exr", img)
    assert not target.exists()
    aerial.image_save(str(target), img)
    with pytest.raises(ValueError, match="path.*NUL"):
        aerial.image_load(str(target) + "\0junk")
    with pytest.raises(ValueError, match="path.*NUL"):
        aerial.image_load(os.fsencode(str(target)) + b"\0junk")
    with pytest.raises(ValueError, match="name.*NUL"):
        aerial.Context(camera="cie1931\0-extra")


# ---- a wavelength step too small for the grid is a named argument error ------------------
def test_tiny_wavelength_step_is_invalid_argument():
    for step in (400 / 2**31, 1e-3):
        with pytest.raises(aerial.InvalidArgumentError, match="wavelength_step_nm"):
            aerial.Context(wavelength_step_nm=step)
    assert aerial.Context(wavelength_step_nm=0.01).wavelength_step_nm == 0.01


def test_csv_error_does_not_echo_a_huge_field(tmp_path):
    p = tmp_path / "cam.csv"
    p.write_text("wavelength_nm,r,g,b\n380," + "x" * 100000 + ",0.1,0.1\n")
    with pytest.raises(aerial.ParseError) as e:
        aerial.Context().load_camera_csv(str(p))
    assert len(str(e.value)) < 600


# ---- a sky without structure warns and reports σ = inf, not "converged" -------------------
@pytest.mark.parametrize("kind", ["uniform", "noise", "tiny"])
def test_sky_without_structure_is_flagged(kind):
    rng = np.random.default_rng(2)
    sky = {"uniform": np.full((192, 192, 3), 128, np.uint8),
           "noise": rng.integers(20, 250, (192, 192, 3)).astype(np.uint8),
           "tiny": np.array([[[100, 120, 200], [90, 110, 190]],
                             [[80, 100, 180], [70, 90, 170]]], np.uint8)}[kind]
    with pytest.warns(aerial.PoorFitWarning, match="no usable sky structure"):
        r = aerial.estimate_turbidity(sky, (np.radians(40), np.radians(135)))
    assert r.flags & N.ESTIMATE_NO_STRUCTURE and r.poor_fit
    assert np.isinf(r.turbidity_sigma) and np.isinf(r.attenuation_turbidity_sigma)
    assert r.termination != "converged" and not r.usable
