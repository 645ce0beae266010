"""Sky model (docs/equations.md §2) against a numpy re-implementation, projection conventions (docs/conventions.md), sky
synthesis → turbidity estimation round trips (Sect. 3), airlight, and image I/O."""

import math

import numpy as np
import pytest

import aerial
from support import requires

# docs/equations.md §2, Preetham 1999 appendix (4-digit table): rows A..E as (slope in T, intercept)
PEREZ = {
    "Y": [(0.1787, -1.4630), (-0.3554, 0.4275), (-0.0227, 5.3251), (0.1206, -2.5771),
          (-0.0670, 0.3703)],
    "x": [(-0.0193, -0.2592), (-0.0665, 0.0008), (-0.0004, 0.2125), (-0.0641, -0.8989),
          (-0.0033, 0.0452)],
    "y": [(-0.0167, -0.2608), (-0.0950, 0.0092), (-0.0079, 0.2102), (-0.0441, -1.6537),
          (-0.0109, 0.0529)],
}
M_X = np.array([[0.00166, -0.00375, 0.00209, 0.0], [-0.02903, 0.06377, -0.03202, 0.00394],
                [0.11693, -0.21196, 0.06052, 0.25886]])
M_Y = np.array([[0.00275, -0.00610, 0.00317, 0.0], [-0.04214, 0.08970, -0.04153, 0.00516],
                [0.15346, -0.26756, 0.06670, 0.26688]])


def perez_F(channel, T, theta, gamma):
    A, B, C, D, E = (a * T + b for a, b in PEREZ[channel])
    return (1 + A * np.exp(B / np.cos(theta))) * (1 + C * np.exp(D * gamma) + E * np.cos(gamma) ** 2)


def angle_between(d1, d2):
    (z1, a1), (z2, a2) = d1, d2
    c = (np.sin(z1) * np.sin(z2) * np.cos(a1 - a2) + np.cos(z1) * np.cos(z2))
    return np.arccos(np.clip(c, -1.0, 1.0))


def zenith_xyY(T, theta_s):
    tv = np.array([T * T, T, 1.0])
    sv = np.array([theta_s ** 3, theta_s ** 2, theta_s, 1.0])
    chi = (4.0 / 9.0 - T / 120.0) * (math.pi - 2 * theta_s)
    Yz = ((4.0453 * T - 4.9710) * math.tan(chi) - 0.2155 * T + 2.4192) * 1000.0  # cd/m²
    return tv @ M_X @ sv, tv @ M_Y @ sv, Yz


@requires("aerial_sky_zenith_xyY")
def test_zenith_check_value_and_formula():
    x, y, _ = aerial.zenith_xyY(2.0, 0.0)
    # SPEC check (x_z, y_z)(T = 2, θ_s = 0) = (0.26673, 0.27718), quoted to 5 decimals; the
    # 5-decimal matrices give (0.26674, 0.27720): hold it to 3e-5.
    assert abs(x - 0.26673) <= 3e-5 and abs(y - 0.27718) <= 3e-5
    for T in (2.0, 3.5, 7.0, 12.0):
        for ts in (0.1, 0.5, 1.0, 1.4):
            got = aerial.zenith_xyY(T, ts)
            np.testing.assert_allclose(got, zenith_xyY(T, ts), rtol=1e-9)


@requires("aerial_sky_luminance_ratio", "aerial_sky_xyY")
def test_luminance_ratio_and_xyY_match_numpy_perez():
    rng = np.random.default_rng(4)
    for _ in range(100):
        T = rng.uniform(1.8, 20.0)
        sun = (rng.uniform(0.05, 1.45), rng.uniform(0, 2 * math.pi))
        view = (rng.uniform(0.0, 1.45), rng.uniform(0, 2 * math.pi))
        ref = (rng.uniform(0.0, 1.45), rng.uniform(0, 2 * math.pi))
        want = (perez_F("Y", T, view[0], angle_between(view, sun))
                / perez_F("Y", T, ref[0], angle_between(ref, sun)))
        assert aerial.luminance_ratio(T, sun, view, ref) == pytest.approx(want, rel=1e-9)
        xz, yz, Yz = zenith_xyY(T, sun[0])
        g = angle_between(view, sun)
        want_xyY = [xz * perez_F("x", T, view[0], g) / perez_F("x", T, 0.0, sun[0]),
                    yz * perez_F("y", T, view[0], g) / perez_F("y", T, 0.0, sun[0]),
                    Yz * perez_F("Y", T, view[0], g) / perez_F("Y", T, 0.0, sun[0])]
        np.testing.assert_allclose(aerial.xyY(T, sun, view), want_xyY, rtol=1e-9)


@requires("aerial_sky_luminance_ratio")
def test_sky_domain_is_enforced():
    with pytest.raises(aerial.OutOfDomainError, match="(?i)turbidity"):
        aerial.luminance_ratio(1.2, (0.5, 0.0), (0.3, 1.0))
    with pytest.raises(aerial.OutOfDomainError):
        aerial.luminance_ratio(3.0, (1.7, 0.0), (0.3, 1.0))   # sun below the horizon
    with pytest.raises(aerial.OutOfDomainError):
        aerial.luminance_ratio(3.0, (0.5, 0.0), (1.8, 1.0))   # view below the horizon


# ------------------------------------------------------------------------------------------------
# Projections (docs/conventions.md conventions)
# ------------------------------------------------------------------------------------------------
@requires("aerial_projection_defaults", "aerial_projection_pixel_to_direction",
          "aerial_projection_direction_to_pixel")
def test_fisheye_conventions():
    p = aerial.Projection("fisheye-equidistant", width=200, height=200)
    zen = p.pixel_to_direction(100.0, 100.0)
    assert zen.zenith_rad == pytest.approx(0.0, abs=1e-9)
    top = p.pixel_to_direction(100.0, 0.5)     # top of the image: north, near the horizon
    assert top.zenith_rad == pytest.approx(math.pi / 2 * 99.5 / 100, rel=1e-9)  # r = f·θ
    assert math.cos(top.azimuth_rad) == pytest.approx(1.0, abs=1e-9)
    left = p.pixel_to_direction(0.5, 100.0)    # east at the LEFT (seen from below)
    assert left.azimuth_rad % (2 * math.pi) == pytest.approx(math.pi / 2, abs=1e-9)
    assert p.pixel_to_direction(1.0, 1.0) is None   # outside the image circle
    rotated = aerial.Projection("fisheye-equidistant", width=200, height=200,
                                north_rad=math.radians(30))
    d = rotated.pixel_to_direction(100.0, 0.5)
    assert d.azimuth_rad % (2 * math.pi) == pytest.approx(math.radians(30), abs=1e-9)
    eq = aerial.Projection("fisheye-equisolid", width=300, height=200)
    d = eq.pixel_to_direction(150.0 + 50.0, 100.0)  # r = 2f·sin(θ/2), f = R / (2 sin(fov/4))
    f = 100.0 / (2 * math.sin(math.pi / 4))
    assert d.zenith_rad == pytest.approx(2 * math.asin(50.0 / (2 * f)), rel=1e-9)
    assert d.azimuth_rad % (2 * math.pi) == pytest.approx(3 * math.pi / 2, abs=1e-9)  # right = west


@requires("aerial_projection_defaults", "aerial_projection_pixel_to_direction",
          "aerial_projection_direction_to_pixel")
@pytest.mark.parametrize("kind", ["fisheye-equidistant", "fisheye-equisolid", "equirectangular"])
def test_projection_round_trip(kind):
    p = aerial.Projection(kind, width=320, height=240)
    rng = np.random.default_rng(8)
    n = 0
    for _ in range(300):
        x, y = rng.uniform(0, 320), rng.uniform(0, 240)
        d = p.pixel_to_direction(x, y)
        if d is None:
            continue
        back = p.direction_to_pixel(d)
        assert back is not None
        assert back == pytest.approx((x, y), abs=1e-6)
        n += 1
    assert n > 100


@requires("aerial_projection_defaults", "aerial_projection_pixel_to_direction")
def test_equirectangular_conventions():
    p = aerial.Projection("equirectangular", width=360, height=180, north_rad=math.radians(10))
    top = p.pixel_to_direction(180.0, 0.5)
    assert top.zenith_rad == pytest.approx(math.radians(0.5), abs=1e-9)
    left = p.pixel_to_direction(0.0 + 1e-9, 90.0)
    assert left.azimuth_rad % (2 * math.pi) == pytest.approx(math.radians(10), abs=1e-6)
    right = p.pixel_to_direction(90.0, 90.0)  # a quarter turn to the right: +90° azimuth
    assert right.azimuth_rad % (2 * math.pi) == pytest.approx(math.radians(100), abs=1e-6)


# ------------------------------------------------------------------------------------------------
# Synthesis → estimation
# ------------------------------------------------------------------------------------------------
SUN = (math.radians(50.0), math.radians(200.0))


@requires("aerial_sky_render", "aerial_sky_render_desc_defaults", "aerial_turbidity_estimate",
          "aerial_estimate_options_defaults", "aerial_estimate_result_defaults")
@pytest.mark.parametrize("T", [2.0, 5.0, 9.0])
@pytest.mark.parametrize("dtype", [np.float32, np.uint8])
def test_estimate_recovers_rendered_turbidity(T, dtype):
    sky = aerial.sky_render(256, 256, turbidity=T, sun=SUN, dtype=dtype)
    assert sky.dtype == dtype and sky.shape == (256, 256, 3)
    # Table 1 bounds: |mean − T| ≤ 0.002 (float) / 0.02 (8-bit) over 100 runs; one run of 100 samples
    # is held to 5× that (σ of one run ≤ 0.03 for 8-bit).
    tol = 0.01 if dtype == np.float32 else 0.1
    temps = []
    for seed in range(1, 6):
        r = aerial.estimate_turbidity(sky, SUN, seed=seed)
        assert r.termination in ("converged", "no_convergence")
        assert r.samples_used > 50
        temps.append(r.turbidity)
    assert abs(np.mean(temps) - T) <= tol, temps


@requires("aerial_turbidity_estimate_samples", "aerial_estimate_options_defaults",
          "aerial_estimate_result_defaults")
@pytest.mark.parametrize("T", [1.9, 3.0, 6.5, 15.0])
def test_estimate_from_samples_of_numpy_perez(T):
    """Explicit samples made by the numpy Perez model at any luminance scale give T back."""
    rng = np.random.default_rng(int(T * 10))
    dirs = []
    while len(dirs) < 150:
        d = (math.acos(rng.uniform(math.cos(math.radians(84)), 1.0)), rng.uniform(0, 2 * math.pi))
        if angle_between(d, SUN) > math.radians(10):
            dirs.append(d)
    dirs = np.array(dirs)
    lum = 37.5 * perez_F("Y", T, dirs[:, 0], angle_between((dirs[:, 0], dirs[:, 1]), SUN))
    r = aerial.estimate_turbidity_samples(dirs, lum, SUN)
    assert r.termination == "converged"
    assert r.turbidity == pytest.approx(T, abs=1e-3)
    assert r.samples_used == len(dirs)


@requires("aerial_airlight_estimate", "aerial_projection_defaults")
def test_airlight_of_uniform_sky():
    sky = np.empty((128, 128, 3), dtype=np.float32)
    sky[...] = (0.31, 0.42, 0.57)
    a = aerial.airlight_estimate(sky, band_rad=math.radians(10), percentile=95)
    np.testing.assert_allclose(a, (0.31, 0.42, 0.57), rtol=1e-6)


# ------------------------------------------------------------------------------------------------
# Image I/O
# ------------------------------------------------------------------------------------------------
@requires("aerial_image_save", "aerial_image_load")
def test_image_round_trips(tmp_path):
    rng = np.random.default_rng(2)
    u8 = rng.integers(0, 256, (17, 23, 3), dtype=np.uint8)
    aerial.image_save(str(tmp_path / "a.png"), u8)
    back, transfer = aerial.image_load(str(tmp_path / "a.png"), return_transfer=True)
    assert transfer == "srgb"
    np.testing.assert_array_equal(back, u8)
    f = rng.uniform(0, 4, (9, 11, 3)).astype(np.float32)
    aerial.image_save(str(tmp_path / "a.exr"), f)
    np.testing.assert_array_equal(aerial.image_load(str(tmp_path / "a.exr")), f)
    depth = rng.uniform(0, 1e5, (9, 11)).astype(np.float32)
    depth[0, 0] = np.inf
    aerial.image_save(str(tmp_path / "d.exr"), depth)
    np.testing.assert_array_equal(aerial.image_load(str(tmp_path / "d.exr")), depth)
    # a crop (row-strided view, no copy in the binding) saves the crop
    aerial.image_save(str(tmp_path / "crop.png"), u8[3:9, 5:20])
    np.testing.assert_array_equal(aerial.image_load(str(tmp_path / "crop.png")), u8[3:9, 5:20])


def test_airlight_ring_faces_the_sun():
    """The per-azimuth ring is brightest in the sector below the sun (azimuth 0 here)."""
    img = aerial.sky_render(128, 128, turbidity=4.0, sun=(np.radians(30.0), 0.0))
    ring = aerial.airlight_ring_estimate(img, 8)
    assert ring.shape == (8, 3) and np.all(np.isfinite(ring)) and np.all(ring >= 0)
    assert ring[0].sum() > ring[4].sum()
    with pytest.raises(aerial.InvalidArgumentError, match="ring_count"):
        aerial.airlight_ring_estimate(img, 0)
