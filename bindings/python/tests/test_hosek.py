"""Hosek–Wilkie 2012 through the binding: aerial.hosek_wilkie_xyz against the independent numpy
implementation (hosek_reference.py, written from docs/equations.md §6), its domain errors, Hosek–Wilkie skies
rendered by the library and estimated back, and the Preetham (attenuation) turbidity of such a sky.
"""

import math
import warnings

import numpy as np
import pytest

import aerial
import hosek_reference as hr
from support import requires

HW = ("aerial_sky_hosek_wilkie_xyz",)
RTOL = 1e-6


def _rel_err(got, want):
    # The model's X, Y, Z may cross zero (low suns, clear skies: the fit is not positive
    # everywhere); 1e-12 absolute keeps an exact zero from dividing by zero.
    return np.max(np.abs(got - want) / (np.abs(want) + 1e-12))


# ------------------------------------------------------------------------------------------------
# Radiance against the numpy reference
# ------------------------------------------------------------------------------------------------
@requires(*HW)
@pytest.mark.parametrize("row", hr.SPEC_CHECK_VALUES, ids=lambda r: "T%g-a%g" % (r[3], r[4]))
def test_spec_check_values(row):
    """docs/equations.md §6's table (6 significant digits) and the reference agree with the library."""
    th, g, eta, T, a = (math.radians(row[0]), math.radians(row[1]), math.radians(row[2]), row[3],
                        row[4])
    got = aerial.hosek_wilkie_xyz(T, a, eta, th, g)
    assert got.shape == (3,)
    np.testing.assert_allclose(got, [float(v) for v in row[5:]], rtol=5e-6)
    np.testing.assert_allclose(got, hr.hosek_xyz(th, g, eta, T, a), rtol=RTOL)


GRID_T = [1.0, 1.5, 2.0, 2.37, 4.0, 5.5, 6.999, 9.0, 9.75, 10.0]
GRID_ALBEDO = [0.0, 0.2, 0.55, 1.0]


def _check_grid(T, albedo, etas):
    theta = np.radians(np.linspace(0.0, 90.0, 10))
    gamma = np.radians(np.linspace(0.0, 180.0, 13))
    tt, gg = np.meshgrid(theta, gamma, indexing="ij")
    bad = []
    for eta in etas:
        got = aerial.hosek_wilkie_xyz(T, albedo, eta, tt, gg)
        assert got.shape == tt.shape + (3,)
        assert np.all(np.isfinite(got))
        want = hr.hosek_xyz(tt, gg, eta, T, albedo)
        err = _rel_err(got, want)
        if err > RTOL:
            bad.append("eta %.1f°: relative error %.3g (max |Δ| %.3g)"
                       % (math.degrees(eta), err, np.max(np.abs(got - want))))
    assert not bad, "T %g albedo %g: %s" % (T, albedo, "; ".join(bad))


@requires(*HW)
@pytest.mark.parametrize("T", GRID_T)
@pytest.mark.parametrize("albedo", GRID_ALBEDO)
def test_xyz_matches_numpy_reference_on_a_grid(T, albedo):
    """Integer and non-integer T (the turbidity interpolation, T = 10 alone), albedo at the ends
    and inside (the albedo interpolation), sun elevation (0, 90°], θ 0–90°, γ 0–180°."""
    _check_grid(T, albedo, np.radians([0.5, 2.0, 10.0, 27.5, 45.0, 63.0, 80.0, 90.0]))


@requires(*HW)
@pytest.mark.parametrize("T", GRID_T)
@pytest.mark.parametrize("albedo", GRID_ALBEDO)
def test_xyz_matches_numpy_reference_with_the_sun_on_the_horizon(T, albedo):
    """η = 0 is in the domain (docs/equations.md §6: [0, π/2]); there the Bézier variable x = (η/(π/2))^⅓ is 0
    and only the first control point counts."""
    _check_grid(T, albedo, [0.0, 1e-12])


@requires(*HW)
def test_xyz_matches_numpy_reference_at_random_points():
    rng = np.random.default_rng(2012)
    n = 400
    T = rng.uniform(1.0, 10.0, n)
    a = rng.uniform(0.0, 1.0, n)
    eta = rng.uniform(0.0, math.pi / 2, n)
    th = rng.uniform(0.0, math.pi / 2, n)
    g = rng.uniform(0.0, math.pi, n)
    got = aerial.hosek_wilkie_xyz(T, a, eta, th, g)  # every argument vectorised
    assert got.shape == (n, 3)
    want = np.array([hr.hosek_xyz(th[i], g[i], eta[i], T[i], a[i]) for i in range(n)])
    err = np.abs(got - want) / np.abs(want)
    worst = int(np.argmax(np.max(err, axis=1)))
    assert err.max() <= RTOL, "worst at T %.4f albedo %.4f eta %.4f theta %.4f gamma %.4f: %.3g" % (
        T[worst], a[worst], eta[worst], th[worst], g[worst], err.max())


@requires(*HW)
@pytest.mark.parametrize("args,name", [
    ((0.99, 0.2, 0.5, 0.3, 0.4), "turbidity"),
    ((10.01, 0.2, 0.5, 0.3, 0.4), "turbidity"),
    ((3.0, -0.01, 0.5, 0.3, 0.4), "albedo"),
    ((3.0, 1.01, 0.5, 0.3, 0.4), "albedo"),
    ((3.0, 0.2, -0.01, 0.3, 0.4), "elevation"),
    ((3.0, 0.2, math.pi / 2 + 0.01, 0.3, 0.4), "elevation"),
    ((3.0, 0.2, 0.5, math.pi / 2 + 0.01, 0.4), "view_zenith"),
    ((3.0, 0.2, 0.5, -0.01, 0.4), "view_zenith"),
    ((3.0, 0.2, 0.5, 0.3, math.pi + 0.01), "gamma"),
    ((3.0, 0.2, 0.5, 0.3, -0.01), "gamma"),
])
def test_out_of_domain_names_the_argument(args, name):
    with pytest.raises(aerial.OutOfDomainError) as e:
        aerial.hosek_wilkie_xyz(*args)
    assert e.value.function == "aerial_sky_hosek_wilkie_xyz"
    assert name in e.value.message, e.value.message
    # one bad element of an array raises too
    with pytest.raises(aerial.OutOfDomainError):
        aerial.hosek_wilkie_xyz(*[np.array([3.0, v]) if i == 0 else v for i, v in enumerate(args)])


@requires(*HW)
def test_non_finite_is_invalid_argument():
    with pytest.raises(aerial.InvalidArgumentError, match="turbidity"):
        aerial.hosek_wilkie_xyz(math.nan, 0.2, 0.5, 0.3, 0.4)


@requires("aerial_sky_model_name")
def test_sky_model_names_and_constants():
    assert aerial.sky_model_name(aerial.SKY_MODEL_PREETHAM) == "preetham"
    assert aerial.sky_model_name(aerial.SKY_MODEL_HOSEK_WILKIE) == "hosek-wilkie"
    assert aerial.sky_model_name(2) is None and aerial.sky_model_name(-1) is None
    assert aerial.SKY_MODELS == ("preetham", "hosek-wilkie")
    assert (aerial.HOSEK_TURBIDITY_MIN, aerial.HOSEK_TURBIDITY_MAX) == (1.0, 10.0)
    assert aerial.DEFAULT_GROUND_ALBEDO == 0.2
    assert aerial.sky_model_from("Hosek_Wilkie") == 1 and aerial.sky_model_from(0) == 0
    with pytest.raises(aerial.NotFoundError, match="sky_model"):
        aerial.sky_model_from("cie")


# ------------------------------------------------------------------------------------------------
# Rendered Hosek–Wilkie skies, estimated back
# ------------------------------------------------------------------------------------------------
RENDER = ("aerial_sky_render", "aerial_turbidity_estimate", "aerial_sky_hosek_wilkie_xyz",
          "aerial_attenuation_turbidity_from_hosek_wilkie")
CASES = [  # (T, sun zenith °, sun azimuth °, albedo)
    (1.6, 30.0, 120.0, 0.2),
    (2.5, 45.0, 180.0, 0.2),
    (4.0, 60.0, 250.0, 0.0),
    (6.5, 20.0, 40.0, 0.5),
    (9.0, 50.0, 300.0, 0.2),
]


def _hw_sky(T, sun, albedo, size=256):
    return aerial.sky_render(size, size, turbidity=T, sun=sun, sky_model="hosek-wilkie",
                             ground_albedo=albedo, dtype=np.float32)


@requires(*RENDER)
@pytest.mark.parametrize("T,zen,azi,albedo", CASES)
def test_rendered_hosek_wilkie_sky_gives_its_turbidity_back(T, zen, azi, albedo):
    sun = (math.radians(zen), math.radians(azi))
    sky = _hw_sky(T, sun, albedo)
    assert sky.dtype == np.float32 and sky.shape == (256, 256, 3)
    # the renderer draws Hosek–Wilkie, not Preetham: it differs from the Preetham sky of that T
    assert not np.allclose(sky, aerial.sky_render(256, 256, turbidity=max(T, 1.7), sun=sun,
                                                  dtype=np.float32), rtol=0.02)
    r = aerial.estimate_turbidity(sky, sun, sky_model="hosek-wilkie", ground_albedo=albedo)
    assert r.sky_model == "hosek-wilkie" and r.ground_albedo == albedo
    assert r.termination in ("converged", "no_convergence")
    assert abs(r.turbidity - T) <= 0.05, r
    assert not r.poor_fit and r.warnings == []
    # attenuation_turbidity is the Preetham T of the fitted Hosek–Wilkie sky (the estimate's T,
    # albedo and final sun) over a fixed even spread of directions: the function
    # attenuation_turbidity_of_hosek_wilkie exactly (core/estimate/attenuation_turbidity.hpp).
    at = aerial.attenuation_turbidity_of_hosek_wilkie(r.turbidity, albedo, r.sun.zenith_rad)
    assert r.attenuation_turbidity == pytest.approx(at, abs=1e-12)
    assert r.attenuation_turbidity_sigma >= 0


@requires(*RENDER)
@pytest.mark.parametrize("T,zen,azi,albedo", CASES)
def test_preetham_fit_of_a_hosek_wilkie_sky_is_its_attenuation_turbidity(T, zen, azi, albedo):
    """attenuation_turbidity_of_hosek_wilkie is the plain log-luminance least-squares Preetham fit
    of the sky; the same fit of the rendered frame (robust_mode off: a model sky has no clouds,
    only the two models' shape difference, which RANSAC would take for outliers) agrees."""
    sun = (math.radians(zen), math.radians(azi))
    sky = _hw_sky(T, sun, albedo)
    with warnings.catch_warnings():
        # Preetham cannot follow some Hosek–Wilkie skies (RMS log residual up to 0.3): flagged
        # HIGH_RESIDUAL, which is not what this test is about
        warnings.simplefilter("ignore", aerial.PoorFitWarning)
        r = aerial.estimate_turbidity(sky, sun, sky_model="preetham", sample_count=400,
                                      robust_mode="off")
    assert r.sky_model == "preetham"
    assert r.attenuation_turbidity == r.turbidity  # Preetham: the same quantity
    want = aerial.attenuation_turbidity_of_hosek_wilkie(T, albedo, sun[0])
    assert abs(r.attenuation_turbidity - want) <= 0.1, (r.attenuation_turbidity, want)


@requires("aerial_attenuation_turbidity_from_hosek_wilkie")
def test_attenuation_turbidity_of_hosek_wilkie_domain_and_monotony():
    z = math.radians(35.0)
    values = [aerial.attenuation_turbidity_of_hosek_wilkie(T, 0.3, z) for T in (1, 2, 4, 6, 8, 10)]
    assert all(aerial.SKY_TURBIDITY_MIN <= v <= aerial.SKY_TURBIDITY_MAX for v in values)
    assert values == sorted(values), values
    with pytest.raises(aerial.OutOfDomainError, match="turbidity"):
        aerial.attenuation_turbidity_of_hosek_wilkie(11.0, 0.3, z)
    with pytest.raises(aerial.OutOfDomainError, match="albedo"):
        aerial.attenuation_turbidity_of_hosek_wilkie(3.0, 1.5, z)
    with pytest.raises(aerial.InvalidArgumentError, match="sun_zenith"):
        aerial.attenuation_turbidity_of_hosek_wilkie(3.0, 0.3, math.nan)


@requires("aerial_attenuation_turbidity_from_hosek_wilkie")
@pytest.mark.parametrize("T", [2.0, 3.0, 4.0, 6.0, 8.0])
def test_attenuation_turbidity_matches_an_independent_preetham_fit_of_hosek_wilkie(T):
    """The conversion against kider_reference.preetham_equivalent_turbidity: numpy's Hosek–Wilkie
    and Preetham, scipy's least squares on log luminance with a free scale, over 204 Fibonacci
    directions (the library: its own models and fit over 160). Both fit an even spread of the sky
    with the circumsolar 10° left out; the direction sets differ, and a misfit model's best T
    depends on them: measured ≤ 0.008 here; bound 0.02."""
    kr = pytest.importorskip("kider_reference")
    zen, albedo = math.radians(35.0), 0.3
    ours = aerial.attenuation_turbidity_of_hosek_wilkie(T, albedo, zen)
    ref = kr.preetham_equivalent_turbidity(T, zen, albedo)
    assert ours == pytest.approx(ref, abs=0.02), (ours, ref)
