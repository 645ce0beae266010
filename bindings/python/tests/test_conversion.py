"""Array inputs: float64 (numpy's default), float16, integers, lists and
non-contiguous views are accepted wherever float32 images, depths or arrays are read, converted
once (a copy) to float32; C-contiguous and row-strided uint8/float32 arrays are used in place;
out= arrays are never converted (the exact dtype, else TypeError naming out)."""

import numpy as np
import pytest

import aerial
from support import require_exports
from aerial.images import View

# float64 → float32 rounds each input once: results agree to float32 rounding of the inputs.
ATOL = 2e-6


@pytest.fixture(scope="module")
def ctx():
    with aerial.Context() as c:
        yield c


def _scene(seed=3, h=12, w=16):
    rng = np.random.default_rng(seed)
    image = rng.random((h, w, 3))                       # float64
    depth = rng.uniform(10.0, 20e3, (h, w))             # float64
    depth[0, :3] = 0.0                                  # no geometry
    return image, depth


def test_views_are_zero_copy_for_float32_and_uint8():
    f = np.zeros((8, 8, 3), np.float32)
    assert View(f, "image").array is f
    crop = np.zeros((20, 30, 3), np.float32)[2:10, 3:20]   # row-strided: still no copy
    assert View(crop, "image").array is crop
    u = np.zeros((8, 8, 4), np.uint8)
    assert View(u, "image").array is u
    d = np.zeros((8, 8), np.float32)
    assert View(d, "depth", format="r32f").array is d


@pytest.mark.parametrize("make", [
    lambda a: a.astype(np.float64), lambda a: a.astype(np.float16),
    lambda a: np.asfortranarray(a), lambda a: a.tolist(),
    lambda a: np.repeat(a, 2, axis=1)[:, ::2],          # column-strided view
])
def test_views_convert_once_when_needed(make):
    a = np.linspace(0, 1, 8 * 8 * 3, dtype=np.float32).reshape(8, 8, 3)
    src = make(a)
    v = View(src, "image")
    assert v.array.dtype == np.float32 and v.array.flags.c_contiguous
    assert v.array is not src and not np.shares_memory(v.array, np.asarray(src))
    np.testing.assert_allclose(v.array, np.asarray(src, dtype=np.float32))


def test_integer_depth_and_bool_mask():
    d = View(np.full((4, 4), 1000, np.int64), "depth", format="r32f")
    assert d.array.dtype == np.float32 and d.array[0, 0] == 1000.0
    m = View(np.ones((4, 4), bool), "mask", format="r8")
    assert m.array.dtype == np.uint8


def test_apply_remove_transfer_float64_equal_float32(ctx):
    image, depth = _scene()
    i32, d32 = image.astype(np.float32), depth.astype(np.float32)
    for fn, args in ((aerial.apply, (3.0, (0.8, 0.85, 0.9))),
                     (aerial.remove, (3.0, (0.8, 0.85, 0.9))),
                     (aerial.transfer, (2.0, 4.0, (0.8, 0.85, 0.9), (0.7, 0.75, 0.9)))):
        want = fn(i32, d32, *args, context=ctx, exact=1)
        got = fn(image, depth, *args, context=ctx, exact=1)
        assert got.dtype == np.float32
        np.testing.assert_allclose(got, want, atol=ATOL, rtol=1e-6)
        # a list image and a list depth
        got = fn(image.tolist(), depth.tolist(), *args, context=ctx, exact=1)
        np.testing.assert_allclose(got, want, atol=ATOL, rtol=1e-6)


def test_apply_extra_arrays_convert(ctx):
    image, depth = _scene(seed=5)
    i32, d32 = image.astype(np.float32), depth.astype(np.float32)
    az = np.linspace(0, 6, depth.size).reshape(depth.shape)
    ring = np.array([[0.8, 0.8, 0.9], [0.9, 0.9, 1.0]])
    want = aerial.apply(i32, d32, 3.0, context=ctx, view_azimuth=az.astype(np.float32),
                        airlight_ring=ring.astype(np.float32))
    got = aerial.apply(image, depth, 3.0, context=ctx, view_azimuth=az.tolist(),
                       airlight_ring=ring.tolist())
    np.testing.assert_allclose(got, want, atol=ATOL, rtol=1e-6)


def test_out_must_have_the_exact_dtype(ctx):
    image, depth = _scene(seed=7)
    with pytest.raises(TypeError, match="out.*float64"):
        aerial.apply(image.astype(np.float32), depth, 3.0, context=ctx,
                     out=np.zeros(image.shape, np.float64))
    with pytest.raises(TypeError, match="out"):
        aerial.apply(image, depth, 3.0, context=ctx, out=image)   # float64 in place: no
    out = np.zeros(image.shape, np.float32)
    r = aerial.apply(image, depth, 3.0, context=ctx, out=out)
    assert r is out and out.any()
    with pytest.raises(TypeError, match="out.*float64"):
        aerial.sky_render(out=np.zeros((8, 8, 3), np.float64), turbidity=3.0, sun=(0.5, 0.0))


def test_estimate_float64_equal_float32():
    sun = (np.radians(40.0), np.radians(135.0))
    sky = aerial.sky_render(64, 64, turbidity=3.0, sun=sun)       # float32 linear
    opts = dict(sample_count=400, seed=7, robust_mode="off")
    want = aerial.estimate_turbidity(sky, sun, **opts)
    got = aerial.estimate_turbidity(sky.astype(np.float64), sun, **opts)
    assert got.turbidity == pytest.approx(want.turbidity, rel=1e-5)
    got = aerial.estimate_turbidity(sky.tolist(), sun, **opts)
    assert got.turbidity == pytest.approx(want.turbidity, rel=1e-5)
    np.testing.assert_allclose(aerial.airlight_estimate(sky.astype(np.float64)),
                               aerial.airlight_estimate(sky), rtol=1e-6)


def test_attenuation_and_lut_float64_and_lists(ctx):
    d = np.array([0.0, 10.0, 1e3, 2.5e4])
    want = aerial.attenuation(d, 3.0, context=ctx)
    np.testing.assert_array_equal(aerial.attenuation(d.tolist(), 3.0, context=ctx), want)
    np.testing.assert_array_equal(aerial.attenuation(d.astype(np.float32), 3.0, context=ctx),
                                  aerial.attenuation(d.astype(np.float32).astype(np.float64), 3.0,
                                                     context=ctx))
    np.testing.assert_array_equal(aerial.attenuation(d[::-1][::-1][::2], 3.0, context=ctx),
                                  want[::2])
    t32 = aerial.lut(width=32, turbidity=3.0, context=ctx)
    assert t32.dtype == np.float32
    t64 = aerial.lut(width=np.int64(32), turbidity=np.float64(3.0), max_distance_m=np.float64(2e4),
                     context=ctx)
    t32b = aerial.lut(width=32, turbidity=3.0, max_distance_m=2e4, context=ctx)
    np.testing.assert_array_equal(t64, t32b)
    with pytest.raises(TypeError, match="out.*float64"):
        aerial.lut(width=32, context=ctx, out=np.zeros((1, 32, 4), np.float64))


def test_lut_write_exr_converts_float64_texels(ctx, tmp_path):
    require_exports("aerial_lut_write_exr")  # declared in aerial.h: missing is a failure
    t = aerial.lut(width=16, turbidity=3.0, context=ctx)
    try:
        aerial.lut_write_exr(tmp_path / "a.exr", t, width=16)
    except aerial.UnsupportedError:
        pytest.skip("EXR component not built")
    aerial.lut_write_exr(tmp_path / "b.exr", t.astype(np.float64), width=16)
    assert (tmp_path / "a.exr").read_bytes() == (tmp_path / "b.exr").read_bytes()


def test_unconvertible_inputs_still_refused(ctx):
    depth = np.full((4, 4), 100.0)
    for bad in (np.zeros((4, 4, 3), np.complex64), np.zeros((4, 4, 2)), [["a"] * 4] * 4,
                np.zeros((4, 4, 3), object)):
        with pytest.raises((aerial.InvalidArgumentError, TypeError, ValueError)):
            aerial.apply(bad, depth, 3.0, context=ctx)
