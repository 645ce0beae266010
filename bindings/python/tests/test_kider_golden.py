"""Golden test on measured skies: the 15 Kider et al. 2014 captures of 2013-05-27
(tests/data/kider) estimated through the binding, for both sky models, against the independent
numpy/scipy fit of kider_reference.py.

Per capture: all 81 scanner samples (sample 0 included: it is systematically wrong, the robust
fit has to cope), the sun from aerial's own SPA at the capture's UTC time at the site (apparent
zenith, i.e. with refraction), refine_sun="azimuth", robust_mode auto; Hosek–Wilkie with ground albedo
0.2. The reference drops sample 0 and directions within 10° of the sun, fits log k, the azimuth
offset Δφ and T by plain least squares on log luminance.

Held: Preetham T within 0.1 of the reference's; the refined sun azimuth minus SPA's
within 3° of the reference's Δφ for each model; the sd of Preetham T over the day ≤ 0.05; the sd
of attenuation_turbidity over the day ≤ 0.05 for each model; the two models' attenuation_turbidity
within 0.15 of each other per capture (it is the same atmosphere).
"""

import functools
import math
import os
import warnings

import numpy as np
import pytest

import aerial
import kider_reference as kr
from support import requires

MODELS = ("preetham", "hosek-wilkie")
ALBEDO = 0.2
CAPTURES = kr.capture_files()
IDS = [os.path.basename(p)[11:16] for p in CAPTURES]

pytestmark = requires("aerial_turbidity_estimate_samples", "aerial_sun_position_compute",
                      "aerial_sky_hosek_wilkie_xyz")


def _wrap_deg(a):
    return (a + 180.0) % 360.0 - 180.0


@functools.lru_cache(maxsize=None)
def capture_sun(path):
    sp = aerial.sun_position(kr.capture_utc(path), kr.SITE_LATITUDE, kr.SITE_LONGITUDE,
                             elevation_m=kr.SITE_ALTITUDE_M)
    return sp.apparent_zenith_rad, sp.azimuth_rad


@functools.lru_cache(maxsize=None)
def capture_samples(path):
    cap = kr.load_capture(path)
    assert cap["Y"].shape == (81,), path
    dirs = np.stack([np.radians(cap["zenith_deg"]), np.radians(cap["azimuth_deg"])], axis=1)
    return dirs, cap["Y"]


@functools.lru_cache(maxsize=None)
def library_fit(path, model):
    dirs, lum = capture_samples(path)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", aerial.PoorFitWarning)
        r = aerial.estimate_turbidity_samples(dirs, lum, capture_sun(path), refine_sun="azimuth",
                                              robust_mode="auto", sky_model=model,
                                              ground_albedo=ALBEDO)
    r.caught = [w for w in caught if issubclass(w.category, aerial.PoorFitWarning)]
    return r


@functools.lru_cache(maxsize=None)
def reference_fit(path, model):
    return kr.fit_capture(path, model=model, albedo=ALBEDO)


def azimuth_offset_deg(path, model):
    return _wrap_deg(math.degrees(library_fit(path, model).sun.azimuth_rad
                                  - capture_sun(path)[1]))


def table(model, column):
    """Per-capture lines for failure messages."""
    return "\n".join("  %s: %s" % (i, column(p, model)) for i, p in zip(IDS, CAPTURES))


def test_fifteen_captures():
    assert len(CAPTURES) == 15


@pytest.mark.parametrize("path", CAPTURES, ids=IDS)
@pytest.mark.parametrize("model", MODELS)
def test_fit_is_usable_and_reports_itself(path, model):
    r = library_fit(path, model)
    assert r.sky_model == model
    assert r.termination in ("converged", "no_convergence"), r
    assert r.samples_used == 81
    assert r.flags & aerial.ESTIMATE_SUN_REFINED
    assert r.ground_albedo == ALBEDO
    assert 0 < r.residual_rms < 1 and r.attenuation_turbidity > 0
    # warnings and the PoorFitWarning agree with the flag
    assert bool(r.warnings) == r.poor_fit == bool(r.caught), (r.flags, r.warnings)
    if model == "preetham":
        assert r.attenuation_turbidity == r.turbidity


@pytest.mark.parametrize("path", CAPTURES, ids=IDS)
def test_preetham_turbidity_matches_reference(path):
    got = library_fit(path, "preetham").turbidity
    want = reference_fit(path, "preetham")["turbidity"]
    assert abs(got - want) <= 0.1, "library T %.4f, reference T %.4f" % (got, want)


@pytest.mark.parametrize("path", CAPTURES, ids=IDS)
@pytest.mark.parametrize("model", MODELS)
def test_refined_sun_azimuth_matches_reference(path, model):
    got = azimuth_offset_deg(path, model)
    want = reference_fit(path, model)["azimuth_offset_deg"]
    assert abs(got - want) <= 3.0, "%s: library Δφ %+.2f°, reference Δφ %+.2f°" % (model, got,
                                                                                  want)


def test_preetham_turbidity_is_steady_over_the_day():
    T = np.array([library_fit(p, "preetham").turbidity for p in CAPTURES])
    sd = float(np.std(T, ddof=1))
    assert sd <= 0.05, "sd %.4f (mean %.4f) over:\n%s" % (
        sd, T.mean(), table("preetham", lambda p, m: "%.4f" % library_fit(p, m).turbidity))


@pytest.mark.parametrize("model", MODELS)
def test_attenuation_turbidity_is_steady_over_the_day(model):
    A = np.array([library_fit(p, model).attenuation_turbidity for p in CAPTURES])
    sd = float(np.std(A, ddof=1))
    assert sd <= 0.05, "%s: sd %.4f (mean %.4f) over:\n%s" % (
        model, sd, A.mean(),
        table(model, lambda p, m: "%.4f" % library_fit(p, m).attenuation_turbidity))


@pytest.mark.parametrize("path", CAPTURES, ids=IDS)
def test_both_models_give_the_same_attenuation_turbidity(path):
    p = library_fit(path, "preetham")
    h = library_fit(path, "hosek-wilkie")
    assert abs(p.attenuation_turbidity - h.attenuation_turbidity) <= 0.15, (
        "Preetham %.4f, Hosek–Wilkie %.4f (HW T %.4f)"
        % (p.attenuation_turbidity, h.attenuation_turbidity, h.turbidity))
