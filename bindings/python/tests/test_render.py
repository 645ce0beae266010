"""Apply (Eq. 16), remove (inverse Eq. 16) and transfer (Eq. 18) against numpy.

The expected images are computed here in numpy from Γ that the library's aerial_attenuation_compute()
returns for each pixel's depth (Γ itself is tested against an independent integration in
test_attenuation.py), so these tests check the rendering equations and the image plumbing:
formats, strides, sRGB decode/encode, no-geometry pixels, masks and in-place operation.
"""

import numpy as np
import pytest

import aerial
from support import requires, srgb_decode, srgb_encode

# aerial.h: Γ from the LUT is within 1/1024 of the exact Γ; float32 arithmetic adds
# ≈ 1e-6 on values of order 1.
LUT_GAMMA_TOLERANCE = 1.0 / 1024.0
FLOAT_TOLERANCE = 1e-5
RENDER_SYMBOLS = ("aerial_context_create", "aerial_attenuation_compute", "aerial_render_options_defaults")

AIRLIGHT = np.array([0.82, 0.86, 0.93])
AIRLIGHT_2 = np.array([0.70, 0.74, 0.80])


def _scene(h=48, w=64, seed=3, max_distance_m=60e3):
    rng = np.random.default_rng(seed)
    image = rng.uniform(0.0, 1.0, (h, w, 3)).astype(np.float32)
    # cube-spaced depths from 1 m to max_distance_m, shuffled, with no-geometry pixels (0, +inf)
    depth = (max_distance_m * rng.uniform(0.02, 1.0, (h, w)) ** 3 + 1.0).astype(np.float32)
    no_geometry = rng.uniform(size=(h, w)) < 0.15
    depth[no_geometry & (rng.uniform(size=(h, w)) < 0.5)] = 0.0
    depth[no_geometry & (depth != 0.0)] = np.inf
    return image, depth, no_geometry


def _gamma_of(depth, atmosphere, ctx):
    d = np.where(np.isfinite(depth) & (depth > 0), depth, 0.0).astype(np.float64)
    return aerial.attenuation(d, atmosphere, context=ctx)  # (H, W, 3)


@pytest.fixture(scope="module")
def ctx():
    with aerial.Context(camera="canon-eos-5d-mark-ii") as c:
        yield c


def _eq16(i0, gamma, airlight):
    return i0 * gamma + airlight * (1.0 - gamma)


@requires(*RENDER_SYMBOLS, "aerial_render_apply")
@pytest.mark.parametrize("exact,tolerance", [(1, FLOAT_TOLERANCE),
                                             (0, LUT_GAMMA_TOLERANCE + FLOAT_TOLERANCE)])
def test_apply_float_matches_eq16(ctx, exact, tolerance):
    image, depth, no_geo = _scene()
    atm = aerial.Atmosphere(turbidity=3.2, observer_height_m=150.0)
    out, report = aerial.apply(image, depth, atm, AIRLIGHT, context=ctx, exact=exact,
                               return_report=True)
    want = _eq16(image.astype(np.float64), _gamma_of(depth, atm, ctx), AIRLIGHT)
    # aerial.h: pixels nearer than skip_distance_m (1 − Γ < 1/2048 in every channel) are left
    # bit-identical; they must still be within 1/2048·|I0 − I∞| ≤ 1/2048 of Eq. 16.
    near = ~no_geo & (depth <= report.skip_distance_m)
    geo = ~no_geo & ~near
    assert 0.0 <= report.skip_distance_m < 100.0
    err = np.abs(out[geo] - want[geo]).max()
    assert err <= tolerance, "max |Δ| = %.3g (exact=%d)" % (err, exact)
    np.testing.assert_array_equal(out[no_geo | near], image[no_geo | near])
    if near.any():
        assert np.abs(out[near] - want[near]).max() <= 1.0 / 2048.0 + FLOAT_TOLERANCE
    assert report.pixels_processed + report.pixels_skipped == image.shape[0] * image.shape[1]
    assert report.pixels_skipped == int((no_geo | near).sum())


@requires(*RENDER_SYMBOLS, "aerial_render_apply")
def test_apply_limits(ctx):
    """Eq. 16 at s → 0 is the object, at s → ∞ the airlight."""
    image = np.full((4, 8, 3), 0.25, dtype=np.float32)
    depth = np.full((4, 8), 0.01, dtype=np.float32)
    depth[2:] = 1e8
    atm = aerial.Atmosphere(turbidity=4.0)
    out = aerial.apply(image, depth, atm, AIRLIGHT, context=ctx, exact=1)
    np.testing.assert_allclose(out[:2], 0.25, atol=1e-6)
    np.testing.assert_allclose(out[2:], np.broadcast_to(AIRLIGHT, (2, 8, 3)), atol=1e-6)


@requires(*RENDER_SYMBOLS, "aerial_render_apply")
def test_apply_in_place_leaves_no_geometry_bit_identical(ctx):
    image, depth, no_geo = _scene(seed=5)
    # negative zero in no-geometry pixels must survive bit for bit
    image[no_geo] = np.float32(-0.0)
    image[0, 0] = np.float32(0.123456789)
    depth[0, 0] = np.inf
    before = image.copy()
    atm = aerial.Atmosphere(turbidity=2.5)
    result = aerial.apply(image, depth, atm, AIRLIGHT, out=image, context=ctx)
    assert result is image
    mask = no_geo.copy()
    mask[0, 0] = True
    assert before[mask].tobytes() == image[mask].tobytes()
    assert not np.array_equal(before[~mask], image[~mask])


@requires(*RENDER_SYMBOLS, "aerial_render_apply")
def test_apply_8bit_srgb_agrees_with_float(ctx):
    """u8 sRGB: decode, Eq. 16 in linear, encode. Within one code value of numpy (the
    8-bit and float paths agree within 1/255)."""
    rng = np.random.default_rng(11)
    h, w = 40, 56
    u8 = rng.integers(0, 256, (h, w, 3), dtype=np.uint8)
    _, depth, no_geo = _scene(h, w, seed=11)
    atm = aerial.Atmosphere(turbidity=5.0)
    out = aerial.apply(u8, depth, atm, AIRLIGHT, context=ctx, exact=1)
    assert out.dtype == np.uint8
    want = srgb_encode(_eq16(srgb_decode(u8), _gamma_of(depth, atm, ctx), AIRLIGHT))
    diff = np.abs(out.astype(np.float64) - want)
    assert diff[~no_geo].max() <= 1.0, diff.max()
    np.testing.assert_array_equal(out[no_geo], u8[no_geo])


@requires(*RENDER_SYMBOLS, "aerial_render_apply")
def test_8bit_and_float_paths_agree(ctx):
    """The library's u8 sRGB path and its float path agree within 1/255 (one code value
    after encoding), Γ from the LUT in both."""
    rng = np.random.default_rng(12)
    u8 = rng.integers(0, 256, (32, 48, 3), dtype=np.uint8)
    _, depth, _ = _scene(32, 48, seed=12)
    atm = aerial.Atmosphere(turbidity=2.4)
    out8 = aerial.apply(u8, depth, atm, AIRLIGHT, context=ctx)
    linear = srgb_decode(u8).astype(np.float32)
    outf = aerial.apply(linear, depth, atm, AIRLIGHT, context=ctx)
    assert np.abs(out8.astype(np.float64) - srgb_encode(outf)).max() <= 1.0


@requires(*RENDER_SYMBOLS, "aerial_render_apply")
def test_apply_rgba_and_bgr_and_strided(ctx):
    image, depth, no_geo = _scene(seed=13)
    atm = aerial.Atmosphere(turbidity=2.2)
    want = aerial.apply(image, depth, atm, AIRLIGHT, context=ctx, exact=1)
    # RGBA float: alpha untouched
    rgba = np.concatenate([image, np.linspace(0, 1, image.shape[0] * image.shape[1], dtype=np.float32)
                          .reshape(image.shape[:2] + (1,))], axis=2)
    out = aerial.apply(rgba, depth, atm, AIRLIGHT, context=ctx, exact=1)
    np.testing.assert_array_equal(out[..., 3], rgba[..., 3])
    np.testing.assert_allclose(out[..., :3], want, atol=FLOAT_TOLERANCE)
    # a row-strided crop (no copy in the binding): the same pixels as the crop of the full result
    big = np.zeros((image.shape[0] + 6, image.shape[1] + 10, 3), dtype=np.float32)
    big[3:-3, 4:-6] = image
    crop = big[3:-3, 4:-6]
    assert not crop.flags.c_contiguous
    out = aerial.apply(crop, depth, atm, AIRLIGHT, context=ctx, exact=1)
    np.testing.assert_allclose(out, want, atol=FLOAT_TOLERANCE)
    # BGR8 against RGB8 with swapped airlight
    u8 = (image * 255).astype(np.uint8)
    rgb_out = aerial.apply(u8, depth, atm, AIRLIGHT, context=ctx, exact=1)
    bgr_out = aerial.apply(np.ascontiguousarray(u8[..., ::-1]), depth, atm, AIRLIGHT,
                           context=ctx, exact=1, format="bgr8")
    np.testing.assert_array_equal(bgr_out[..., ::-1], rgb_out)


@requires(*RENDER_SYMBOLS, "aerial_render_apply")
def test_apply_mask(ctx):
    image, depth, _ = _scene(seed=17)
    depth[~np.isfinite(depth) | (depth == 0)] = 5000.0
    mask = np.zeros(depth.shape, dtype=np.uint8)
    mask[:, ::2] = 1
    atm = aerial.Atmosphere(turbidity=3.0)
    out = aerial.apply(image, depth, atm, AIRLIGHT, context=ctx, exact=1, mask=mask)
    np.testing.assert_array_equal(out[:, 1::2], image[:, 1::2])
    want = _eq16(image.astype(np.float64), _gamma_of(depth, atm, ctx), AIRLIGHT)
    np.testing.assert_allclose(out[:, ::2], want[:, ::2], atol=FLOAT_TOLERANCE)


@requires(*RENDER_SYMBOLS, "aerial_render_apply", "aerial_render_remove")
def test_remove_inverts_apply_and_matches_numpy(ctx):
    image, depth, no_geo = _scene(seed=19, max_distance_m=20e3)
    atm = aerial.Atmosphere(turbidity=2.8)
    gamma = _gamma_of(depth, atm, ctx)
    hazy = aerial.apply(image, depth, atm, AIRLIGHT, context=ctx, exact=1)
    back, report = aerial.remove(hazy, depth, atm, AIRLIGHT, context=ctx, exact=1,
                                 return_report=True)
    ok = (~no_geo)[..., None] & (gamma >= 0.05)
    # float32 rounding of the hazy image (≈ 6e-8) is amplified by 1/Γ ≤ 20
    err = np.abs(back - image)[np.broadcast_to(ok, image.shape)]
    assert err.max() <= 20 * FLOAT_TOLERANCE
    # inverse Eq. 16 with the documented floor (aerial.h: I0 = I∞ + (I − I∞)/max(Γ, floor),
    # clamped below at 0), computed in numpy on the same input
    floor = 0.05
    want = np.maximum(AIRLIGHT + (hazy - AIRLIGHT) / np.maximum(gamma, floor), 0.0)
    geo = ~no_geo & (depth > report.skip_distance_m)
    np.testing.assert_allclose(back[geo], want[geo], atol=20 * FLOAT_TOLERANCE, rtol=1e-5)
    untouched = ~geo
    np.testing.assert_array_equal(back[untouched], hazy[untouched])
    assert report.pixels_below_floor == int(np.any(gamma < floor, axis=2)[geo].sum())


def _eq18(i1, g1, g2, a1, a2):
    return i1 * (a2 * g2) / (a1 * g1) + a2 * (1.0 - g2 / g1)


@requires(*RENDER_SYMBOLS, "aerial_render_transfer")
def test_transfer_matches_numpy_eq18(ctx):
    image, depth, no_geo = _scene(seed=23, max_distance_m=15e3)
    t1 = aerial.Atmosphere(turbidity=1.9)
    t2 = aerial.Atmosphere(turbidity=4.36)   # the paper's example (Sect. 6.2.2)
    g1, g2 = _gamma_of(depth, t1, ctx), _gamma_of(depth, t2, ctx)
    want = _eq18(image.astype(np.float64), g1, g2, AIRLIGHT, AIRLIGHT_2)
    geo = ~no_geo
    out = aerial.transfer(image, depth, t1, t2, AIRLIGHT, AIRLIGHT_2, context=ctx, exact=1)
    np.testing.assert_allclose(out[geo], want[geo], atol=FLOAT_TOLERANCE, rtol=1e-5)
    np.testing.assert_array_equal(out[no_geo], image[no_geo])
    # LUT path: bound the error by the sensitivity of Eq. 18 to a 1/1024 error in each Γ
    out_lut = aerial.transfer(image, depth, t1, t2, AIRLIGHT, AIRLIGHT_2, context=ctx)
    i1 = image.astype(np.float64)
    d_dg2 = np.abs(i1 * AIRLIGHT_2 / (AIRLIGHT * g1) - AIRLIGHT_2 / g1)
    d_dg1 = np.abs(-i1 * AIRLIGHT_2 * g2 / (AIRLIGHT * g1 ** 2) + AIRLIGHT_2 * g2 / g1 ** 2)
    bound = LUT_GAMMA_TOLERANCE * (d_dg1 + d_dg2) * 1.05 + FLOAT_TOLERANCE  # 5 %: second order
    assert np.all(np.abs(out_lut - want)[geo] <= bound[geo])


@requires(*RENDER_SYMBOLS, "aerial_render_transfer")
def test_transfer_identity(ctx):
    image, depth, no_geo = _scene(seed=29)
    atm = aerial.Atmosphere(turbidity=3.3, observer_height_m=500.0)
    out = aerial.transfer(image, depth, atm, atm, AIRLIGHT, AIRLIGHT, context=ctx)
    geo = ~no_geo
    np.testing.assert_allclose(out[geo], image[geo], atol=FLOAT_TOLERANCE)
    np.testing.assert_array_equal(out[no_geo], image[no_geo])
    u8 = (image * 255).astype(np.uint8)
    out8 = aerial.transfer(u8, depth, atm, atm, AIRLIGHT, AIRLIGHT, context=ctx)
    assert np.abs(out8.astype(int) - u8.astype(int)).max() <= 1
