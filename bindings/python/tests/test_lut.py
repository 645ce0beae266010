"""LUT textures: the texel ↔ (distance, turbidity | elevation) mapping documented at
aerial_lut_fill in aerial.h, re-implemented in numpy; texel contents; bilinear accuracy
(within 1/1024 of the exact Γ at the default resolution); EXR round trip."""

import math

import numpy as np
import pytest

import aerial
from support import requires

EPS = 0.25  # AERIAL_LUT_TURBIDITY_EPSILON, aerial.h
HALF_PI = math.pi / 2
# The LUT contract (aerial.h): at the default resolution, bilinear lookup stays within 1/1024 of
# the exact Γ.
BILINEAR_TOLERANCE = 1.0 / 1024.0

LUT_SYMBOLS = ("aerial_lut_desc_defaults", "aerial_lut_fill", "aerial_lut_size_bytes",
               "aerial_attenuation_compute")


def warp(a):
    return np.sign(a) * np.sqrt(np.minimum(np.abs(a) / HALF_PI, 1.0))


def unwarp(w):
    return np.sign(w) * w * w * HALF_PI


def texel_params(d, x, y):
    """(s, row parameter) of texel position (x, y): the header's formulas."""
    w, h = d.width, (1 if d.layout == 0 else d.height)
    s = d.max_distance_m * (x / (w - 1)) ** 3
    v = y / (h - 1) if h > 1 else 0.0
    if d.layout == 1:
        row = d.turbidity_min + EPS * ((1 + (d.turbidity_max - d.turbidity_min) / EPS) ** v - 1)
    elif d.layout == 2:
        w0, w1 = warp(d.elevation_min_rad), warp(d.elevation_max_rad)
        row = unwarp(w0 + (w1 - w0) * v)
    else:
        row = 0.0
    return s, row


def params_uv(d, s, row):
    w, h = d.width, (1 if d.layout == 0 else d.height)
    u = np.cbrt(np.clip(s / d.max_distance_m, 0.0, 1.0))
    if d.layout == 1:
        t = np.clip(row, d.turbidity_min, d.turbidity_max)
        v = np.log1p((t - d.turbidity_min) / EPS) / np.log1p((d.turbidity_max - d.turbidity_min) / EPS)
    elif d.layout == 2:
        a = np.clip(row, d.elevation_min_rad, d.elevation_max_rad)
        w0, w1 = warp(d.elevation_min_rad), warp(d.elevation_max_rad)
        v = (warp(a) - w0) / (w1 - w0)
    else:
        v = 0.0
    return (u * (w - 1) + 0.5) / w, (v * (h - 1) + 0.5) / h


def bilinear(texels, u_tex, v_tex):
    """GL_LINEAR with clamp-to-edge at normalised coordinates."""
    h, w = texels.shape[:2]
    x = np.clip(u_tex * w - 0.5, 0, w - 1)
    y = np.clip(v_tex * h - 0.5, 0, h - 1)
    x0 = np.minimum(np.floor(x).astype(int), w - 2) if w > 1 else np.zeros_like(x, int)
    y0 = np.minimum(np.floor(y).astype(int), h - 2) if h > 1 else np.zeros_like(y, int)
    fx, fy = x - x0, y - y0
    y1 = np.minimum(y0 + 1, h - 1)
    t = texels.astype(np.float64)
    top = t[y0, x0] * (1 - fx)[..., None] + t[y0, x0 + 1] * fx[..., None]
    bot = t[y1, x0] * (1 - fx)[..., None] + t[y1, x0 + 1] * fx[..., None]
    return top * (1 - fy)[..., None] + bot * fy[..., None]


DESCS = [
    dict(layout="distance"),
    dict(layout="distance-turbidity"),
    dict(layout="distance-turbidity", width=100, height=20, turbidity_min=1.7, turbidity_max=9.0,
         max_distance_m=40e3),
    dict(layout="distance-elevation"),
    dict(layout="distance-elevation", elevation_min_rad=-0.3, elevation_max_rad=1.2, height=33),
]


@requires("aerial_lut_desc_defaults", "aerial_lut_texel_to_params", "aerial_lut_params_to_uv")
@pytest.mark.parametrize("fields", DESCS, ids=lambda f: "-".join("%s" % v for v in f.values()))
def test_mapping_matches_header_formula(fields):
    d = aerial.LutDesc(**fields).resolved()
    rng = np.random.default_rng(5)
    h = 1 if d.layout == 0 else d.height
    for _ in range(200):
        x, y = rng.uniform(0, d.width - 1), rng.uniform(0, h - 1)
        s, row = aerial.lut_texel_to_params(d, x, y)
        ws, wrow = texel_params(d, x, y)
        assert s == pytest.approx(ws, rel=1e-12, abs=1e-9)
        assert row == pytest.approx(wrow, rel=1e-12, abs=1e-12)
        # inverse: texel position → (s, p) → uv lands on the texel's centre-relative coordinate
        u, v = aerial.lut_params_to_uv(d, s, row)
        assert u == pytest.approx((x + 0.5) / d.width, abs=1e-12)
        if h > 1:
            assert v == pytest.approx((y + 0.5) / h, abs=1e-12)
    # params → uv, including out-of-range values (clamped)
    lo, hi = ((d.turbidity_min, d.turbidity_max) if d.layout == 1 else
              (d.elevation_min_rad, d.elevation_max_rad) if d.layout == 2 else (0.0, 0.0))
    for _ in range(200):
        s = rng.uniform(-0.1, 1.3) * d.max_distance_m
        row = lo + (hi - lo) * rng.uniform(-0.2, 1.2)
        s = max(s, 0.0)
        u, v = aerial.lut_params_to_uv(d, s, row)
        wu, wv = params_uv(d, s, row)
        assert (u, v) == pytest.approx((wu, wv), abs=1e-12)


@requires(*LUT_SYMBOLS, "aerial_context_set_camera")
@pytest.mark.parametrize("fields", DESCS, ids=lambda f: "-".join("%s" % v for v in f.values()))
def test_texels_hold_gamma_and_bilinear_is_within_1_1024(fields):
    atm = aerial.Atmosphere(turbidity=3.3, observer_height_m=120.0)
    with aerial.Context(camera="canon-eos-5d-mark-ii") as ctx:
        d = aerial.LutDesc(**fields).resolved()
        texels = aerial.lut(d, atm, context=ctx)
        h = 1 if d.layout == 0 else d.height
        assert texels.shape == (h, d.width, 4) and texels.dtype == np.float32
        assert aerial.lut_size_bytes(d) == texels.nbytes
        np.testing.assert_array_equal(texels[..., 3], 1.0)

        def exact(s, row):
            a = atm.replace(turbidity=row) if d.layout == 1 else atm
            el = row if d.layout == 2 else 0.0
            return aerial.attenuation([s], a, elevation_rad=el, context=ctx)[0]

        # texel centres hold Γ at their parameters (float32 storage: 1e-6)
        for j in np.linspace(0, h - 1, min(h, 5)).astype(int):
            for i in np.linspace(0, d.width - 1, 7).astype(int):
                s, row = texel_params(d, float(i), float(j))
                np.testing.assert_allclose(texels[j, i, :3], exact(s, row), atol=1e-6)
        # bilinear lookup at random parameters (numpy sampler, the header's coordinates)
        rng = np.random.default_rng(9)
        lo, hi = ((d.turbidity_min, d.turbidity_max) if d.layout == 1 else
                  (d.elevation_min_rad, d.elevation_max_rad) if d.layout == 2 else (0.0, 0.0))
        worst = 0.0
        for k in range(300):
            s = d.max_distance_m * (rng.uniform() ** (3 if k % 2 else 1))
            row = lo + (hi - lo) * rng.uniform()
            u, v = params_uv(d, s, row)
            got = bilinear(texels, np.array(u), np.array(v))
            worst = max(worst, float(np.abs(got - np.r_[exact(s, row), 1.0]).max()))
        if d.width >= 256 and (h == 1 or h >= 64):  # the default resolution the issue bounds
            assert worst <= BILINEAR_TOLERANCE, worst


@requires(*LUT_SYMBOLS, "aerial_lut_write_exr", "aerial_image_load")
@pytest.mark.parametrize("half", [False, True])
def test_exr_round_trip(tmp_path, half):
    d = aerial.LutDesc(layout="distance-turbidity", width=64, height=8, half=half).resolved()
    texels = aerial.lut(d, turbidity=2.0)
    assert texels.dtype == (np.float16 if half else np.float32)
    path = tmp_path / ("lut_half.exr" if half else "lut.exr")
    aerial.lut_write_exr(str(path), texels, d)
    back = aerial.image_load(str(path))
    assert back.shape == (8, 64, 4)
    np.testing.assert_array_equal(back, texels.astype(np.float32))


@requires(*LUT_SYMBOLS)
def test_half_texels_are_rounded_floats():
    atm = aerial.Atmosphere(turbidity=5.0)
    with aerial.Context() as ctx:
        f = aerial.lut(layout="distance-turbidity", atmosphere=atm, context=ctx)
        h = aerial.lut(layout="distance-turbidity", atmosphere=atm, context=ctx, half=True)
    assert h.dtype == np.float16 and h.shape == f.shape
    # IEEE half has an 11-bit significand: relative rounding ≤ 2^-11 (values ≤ 1)
    np.testing.assert_allclose(h.astype(np.float32), f, atol=2.0 ** -11)


def test_bottom_up_row_order_flips_the_rows():
    """row_order='bottom-up' stores the rows reversed (buffer row 0 = T_max), for loaders that put
    scanline 0 at the bottom; the texels are otherwise the top-down ones."""
    d = dict(layout="distance-turbidity", width=32, height=8, turbidity_min=1.7, turbidity_max=9.0)
    top = aerial.lut(**d)
    bottom = aerial.lut(row_order="bottom-up", **d)
    assert top.shape == bottom.shape
    np.testing.assert_array_equal(bottom, top[::-1])
    assert not np.array_equal(bottom, top)
    with pytest.raises(aerial.InvalidArgumentError, match="row_order"):
        aerial.lut(row_order="sideways", **d)
