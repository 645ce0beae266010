"""Γ (Eq. 17) against an independent numpy integration, docs/equations.md §1 check values,
and the analytic properties of Γ.

The numpy model (support.py) re-types docs/equations.md §1 and integrates Eq. 17 as a 1 nm trapezoid over
380–780 nm on linearly interpolated sensitivities read from core/spectral/data; no number here
is taken from the library.
"""

import math

import numpy as np
import pytest

import aerial
from support import (beta_mie, beta_rayleigh, gamma_numpy, requires)

MODELS = ("morales2014", "zhao", "preetham1999")
CAMERAS = ("canon-eos-5d-mark-ii", "nikon-d5100")
TURBIDITIES = (1.0, 1.3, 2.0, 3.0, 4.5, 7.0, 10.0, 14.0, 20.0)
HEIGHTS_M = (0.0, 250.0, 1000.0, 2000.0)
# s ∈ [0, 100] km: dense near 0 (where Γ changes fastest for hazy models) and up to 100 km.
DISTANCES_M = np.unique(np.concatenate([100e3 * np.linspace(0.0, 1.0, 41) ** 3,
                                        np.linspace(0.0, 100e3, 21)]))

# The accuracy target for Γ: max |ΔΓ| ≤ 2e-4 between the library and the independent 1 nm
# integration.
GAMMA_TOLERANCE = 2e-4

ATTENUATION_SYMBOLS = ("aerial_context_create", "aerial_context_set_camera", "aerial_attenuation_compute")


@pytest.fixture(scope="module", params=CAMERAS)
def camera_context(request):
    with aerial.Context(camera=request.param) as ctx:
        yield request.param, ctx


def _max_error(fn, ctx, camera, elevation_rad=0.0, models=MODELS):
    worst = (0.0, None)
    for model in models:
        for t in TURBIDITIES:
            for h in HEIGHTS_M:
                atm = aerial.Atmosphere(turbidity=t, observer_height_m=h, model=model)
                got = fn(DISTANCES_M, atm, elevation_rad=elevation_rad, context=ctx)
                want = gamma_numpy(camera, t, h, model, DISTANCES_M, elevation_rad)
                assert got.shape == (DISTANCES_M.size, 3)
                assert np.all(np.isfinite(got))
                err = np.abs(got - want)
                if err.max() > worst[0]:
                    i = np.unravel_index(np.argmax(err), err.shape)
                    worst = (float(err.max()), dict(model=model, T=t, h0=h, s=DISTANCES_M[i[0]],
                                                    channel="rgb"[i[1]], got=got[i], want=want[i]))
    return worst


@requires(*ATTENUATION_SYMBOLS)
def test_gamma_default_context_matches_numpy(camera_context):
    """The fast path on the default context's wavelength step is within 2e-4 of the 1 nm numpy Γ."""
    camera, ctx = camera_context
    err, where = _max_error(aerial.attenuation, ctx, camera)
    assert err <= GAMMA_TOLERANCE, "max |ΔΓ| = %.3g at %s" % (err, where)


@requires("aerial_context_create", "aerial_context_set_camera", "aerial_attenuation_compute_reference")
def test_gamma_reference_matches_numpy(camera_context):
    """The library's 1 nm double reference agrees with numpy's (same recipe) within 2e-4."""
    camera, ctx = camera_context
    err, where = _max_error(aerial.attenuation_reference, ctx, camera)
    assert err <= GAMMA_TOLERANCE, "max |ΔΓ| = %.3g at %s" % (err, where)


@requires(*ATTENUATION_SYMBOLS)
@pytest.mark.parametrize("elevation_rad", [0.02, 0.3, 1.0, math.pi / 2, -0.05])
def test_gamma_slanted_path_matches_numpy(camera_context, elevation_rad):
    """Slanted paths: the docs/equations.md §1 closed-form optical depth, same 2e-4 tolerance."""
    camera, ctx = camera_context
    err, where = _max_error(aerial.attenuation, ctx, camera, elevation_rad, models=("morales2014",))
    assert err <= GAMMA_TOLERANCE, "max |ΔΓ| = %.3g at %s" % (err, where)


# ------------------------------------------------------------------------------------------------
# docs/equations.md §1 check values
# ------------------------------------------------------------------------------------------------
@requires("aerial_atmosphere_scattering_coefficients")
def test_rayleigh_check_values():
    # SPEC: β_R(550 nm, 0 m) = 0.01356 km⁻¹ without K_R, 0.0141 km⁻¹ with K_R. The values are given
    # to 4 digits: accept half a unit of the last digit.
    br_zhao, _ = aerial.scattering_coefficients(550.0, turbidity=2.0, model="zhao")
    br_pre, _ = aerial.scattering_coefficients(550.0, turbidity=2.0, model="preetham1999")
    br_mor, _ = aerial.scattering_coefficients(550.0, turbidity=2.0, model="morales2014")
    assert abs(br_zhao * 1e3 - 0.01356) <= 0.000005
    assert abs(br_pre * 1e3 - 0.01356) <= 0.000005
    assert abs(br_mor * 1e3 - 0.0141) <= 0.00005
    # Rayleigh does not depend on T.
    assert aerial.scattering_coefficients(550.0, turbidity=9.0)[0] == pytest.approx(br_mor, rel=1e-14)


@requires("aerial_atmosphere_scattering_coefficients")
def test_mie_check_values():
    _, bm = aerial.scattering_coefficients(550.0, turbidity=1.6, model="morales2014")
    # McCartney's "exceptionally clear" 0.0639 km⁻¹ is what K_M was fitted to; K_M = 0.0092 is quoted
    # to 2 significant digits (±0.5 %), and SPEC's own formula gives 0.063845: hold it to 0.1 %.
    assert bm * 1e3 == pytest.approx(0.0639, rel=1e-3)
    _, bm1 = aerial.scattering_coefficients(550.0, turbidity=1.0, model="morales2014")
    assert bm1 == 0.0  # exactly: c(1) = 0
    for t in (1.5, 2.0, 5.0, 12.0):
        _, bm = aerial.scattering_coefficients(550.0, turbidity=t, model="morales2014")
        # SPEC: β_M(550 nm, T, 0 m) ≈ 0.1064·(T − 1) km⁻¹ (4 digits → 5e-4 relative)
        assert bm * 1e3 == pytest.approx(0.1064 * (t - 1.0), rel=5e-4)


@requires("aerial_atmosphere_scattering_coefficients")
@pytest.mark.parametrize("model", MODELS)
def test_scattering_coefficients_match_spec_formulas(model):
    """β_R and β_M at several wavelengths, heights and T equal the re-typed SPEC formulas.
    1e-9 relative: both are double-precision evaluations of the same closed forms (K(λ) at whole
    nanometres, where the 1 nm table needs no interpolation)."""
    for wl in (380.0, 450.0, 550.0, 633.0, 780.0):
        for h in (0.0, 1500.0):
            for t in (1.0, 2.5, 17.0):
                br, bm = aerial.scattering_coefficients(
                    wl, aerial.Atmosphere(turbidity=t, observer_height_m=h, model=model))
                assert br == pytest.approx(float(beta_rayleigh(wl, h, model)), rel=1e-9)
                assert bm == pytest.approx(float(beta_mie(wl, t, h, model)), rel=1e-9, abs=1e-30)


@requires("aerial_visibility_from_turbidity", "aerial_turbidity_from_visibility")
@pytest.mark.parametrize("model", MODELS)
def test_visibility_is_koschmieder_and_round_trips(model):
    for t in (1.2, 2.0, 6.0, 20.0):
        atm = aerial.Atmosphere(turbidity=t, model=model, observer_height_m=300.0)
        v = aerial.visibility(atm)
        beta = beta_rayleigh(550.0, 300.0, model) + beta_mie(550.0, t, 300.0, model)
        assert v == pytest.approx(3.912 / float(beta), rel=1e-9)
        assert aerial.turbidity_from_visibility(v, atm) == pytest.approx(t, rel=1e-7)


@requires("aerial_atmosphere_weather_class", "aerial_weather_class_name")
def test_weather_classes_follow_mccartney():
    # β_M(550) class bounds (km⁻¹); pick T in the middle of each class from the numpy β_M.
    bounds = [0.0, 0.0639, 0.1819, 0.3769, 0.9399, 1.9459, 4.0]
    names = ["exceptionally clear", "very clear", "clear", "light haze", "haze", "fog"]
    for k in range(6):
        mid = 0.5 * (bounds[k] + bounds[k + 1]) * 1e-3
        t = 1.0 + mid / float(beta_mie(550.0, 2.0, 0.0, "morales2014"))
        got = aerial.weather_class(turbidity=t)
        assert got == (k, names[k]), "T = %.3f" % t


# ------------------------------------------------------------------------------------------------
# Γ properties (docs/equations.md §4)
# ------------------------------------------------------------------------------------------------
@requires(*ATTENUATION_SYMBOLS)
@pytest.mark.parametrize("model", MODELS)
def test_gamma_properties(camera_context, model):
    _, ctx = camera_context
    s = np.linspace(0.0, 100e3, 401)
    previous = None
    for t in np.linspace(1.0, 20.0, 12):
        g = aerial.attenuation(s, turbidity=t, model=model, context=ctx)
        assert np.all(g >= 0.0) and np.all(g <= 1.0)
        np.testing.assert_allclose(g[0], 1.0, atol=1e-12)            # Γ(0) = 1
        assert np.all(np.diff(g, axis=0) <= 1e-12)                     # non-increasing in s
        if previous is not None:
            assert np.all(g <= previous + 1e-12)                       # non-increasing in T
        previous = g


@requires("aerial_context_create", "aerial_context_set_camera_sensitivity", "aerial_attenuation_compute",
          "aerial_attenuation_compute_reference")
def test_narrow_band_camera_gives_beer_lambert():
    """A camera seeing one wavelength per channel: Γ_c(s) = exp(−β(λ_c)·s) exactly (a homogeneous
    slab). Each channel is given at 1 nm and is non-zero at λ_c only, so on the 1 nm reference
    grid and on the default 5 nm grid (λ_c are multiples of 5 nm) only λ_c has weight."""
    peaks = (620.0, 550.0, 450.0)
    wl = np.arange(380.0, 781.0, 1.0)
    rgb = np.zeros((wl.size, 3))
    for c, p in enumerate(peaks):
        rgb[wl == p, c] = 1.0
    s = np.array([0.0, 500.0, 5e3, 30e3, 100e3])
    atm = aerial.Atmosphere(turbidity=2.7, observer_height_m=400.0)
    want = np.exp(-np.outer(s, [beta_rayleigh(p, 400.0, "morales2014")
                                + beta_mie(p, 2.7, 400.0, "morales2014") for p in peaks]))
    with aerial.Context(camera=(wl, rgb, "narrow")) as ctx:
        ref = aerial.attenuation_reference(s, atm, context=ctx)
        np.testing.assert_allclose(ref, want, rtol=1e-9, atol=1e-15)
        fast = aerial.attenuation(s, atm, context=ctx)
        np.testing.assert_allclose(fast, want, atol=GAMMA_TOLERANCE)


@requires(*ATTENUATION_SYMBOLS)
def test_slanted_path_tends_to_horizontal(camera_context):
    _, ctx = camera_context
    s = np.linspace(0.0, 50e3, 51)
    atm = aerial.Atmosphere(turbidity=4.0, observer_height_m=100.0)
    horizontal = aerial.attenuation(s, atm, elevation_rad=0.0, context=ctx)
    for alpha in (1e-3, 1e-5, 1e-8):
        slanted = aerial.attenuation(s, atm, elevation_rad=alpha, context=ctx)
        # t(s) differs from β·s by ≈ β·s²·sin α / (2H): at α = 1e-3, s = 50 km, H_M = 1.2 km,
        # the relative change of t is ≈ 2 %; it must shrink with α.
        assert np.max(np.abs(slanted - horizontal)) <= 60.0 * alpha + 1e-9
    # upward paths see less haze than horizontal ones
    up = aerial.attenuation(s, atm, elevation_rad=0.5, context=ctx)
    assert np.all(up >= horizontal - 1e-12)


@requires(*ATTENUATION_SYMBOLS)
def test_attenuation_keeps_shape():
    with aerial.Context(camera="nikon-d5100") as ctx:
        d = np.arange(12.0).reshape(3, 4) * 1000.0
        g = aerial.attenuation(d, turbidity=2.0, context=ctx)
        assert g.shape == (3, 4, 3)
        np.testing.assert_array_equal(g.reshape(-1, 3),
                                      aerial.attenuation(d.reshape(-1), turbidity=2.0, context=ctx))


@requires("aerial_context_create", "aerial_context_load_camera_csv", "aerial_context_set_camera",
          "aerial_context_set_camera_sensitivity", "aerial_attenuation_compute")
def test_camera_by_name_csv_and_array_agree():
    """The built-in Canon curve, the same data loaded from its CSV file, and the same data passed as
    an N×4 array give the same Γ (the built-in tables are compiled from these CSVs)."""
    import os
    from support import SPECTRAL_DATA, CAMERA_FILES, camera_curves
    path = os.path.join(SPECTRAL_DATA, CAMERA_FILES["canon-eos-5d-mark-ii"])
    wl, q = camera_curves("canon-eos-5d-mark-ii")
    s = np.linspace(0.0, 80e3, 33)
    atm = aerial.Atmosphere(turbidity=4.2, observer_height_m=700.0, model="zhao")
    with aerial.Context(camera="canon-eos-5d-mark-ii") as a, aerial.Context(camera=path) as b, \
            aerial.Context(camera=np.column_stack([wl, q])) as c:
        assert a.camera == "canon-eos-5d-mark-ii"
        assert b.camera.endswith(os.path.basename(path))
        ga = aerial.attenuation(s, atm, context=a)
        np.testing.assert_allclose(aerial.attenuation(s, atm, context=b), ga, atol=1e-12)
        np.testing.assert_allclose(aerial.attenuation(s, atm, context=c), ga, atol=1e-12)
