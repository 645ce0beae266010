"""Self-checks of the independent numpy references (hosek_reference, kider_reference) against the numbers
printed in docs/equations.md §6 and data/kider/README.md. These test the references only; `aerial` is not imported.
"""

import math
import os

import numpy as np
import pytest

import hosek_reference as hr


def _one_unit_of_last_digit(printed, significant=6):
    """One unit in the `significant`-th significant digit of a number printed with %g (trailing zeros
    dropped, so '18.321' is 18.3210 and '4.6439' is 4.64390)."""
    v = abs(float(printed))
    return 10.0 ** (math.floor(math.log10(v)) - (significant - 1))


@pytest.mark.parametrize("row", hr.SPEC_CHECK_VALUES, ids=lambda r: "th%g_g%g_eta%g_T%g_a%g" % r[:5])
def test_hosek_wilkie_spec_check_values(row):
    theta, gamma, eta, T, albedo = row[:5]
    printed = row[5:]
    xyz = hr.hosek_xyz(np.radians(theta), np.radians(gamma), np.radians(eta), T, albedo)
    assert xyz.shape == (3,)
    for value, text in zip(xyz, printed):
        # The SPEC prints 6 significant digits: the reference must agree to one unit of the last one
        # (relative <= 1e-5) ...
        assert abs(value - float(text)) <= _one_unit_of_last_digit(text), (value, text)
        # ... and in fact round to the printed text.
        assert "%.6g" % value == text, (value, text)
    y = hr.hosek_luminance(np.radians(theta), np.radians(gamma), np.radians(eta), T, albedo)
    assert y == pytest.approx(xyz[1], rel=1e-14)


def test_hosek_wilkie_vectorised_and_positive():
    theta = np.radians(np.linspace(0.0, 89.0, 30))[:, None]
    gamma = np.radians(np.linspace(0.0, 180.0, 37))[None, :]
    for T in (1.0, 2.5, 10.0):
        for albedo in (0.0, 0.3, 1.0):
            xyz = hr.hosek_xyz(theta, gamma, np.radians(30.0), T, albedo)
            assert xyz.shape == (30, 37, 3)
            assert np.all(np.isfinite(xyz)) and np.all(xyz > 0)
            one = hr.hosek_xyz(theta[7, 0], gamma[0, 11], np.radians(30.0), T, albedo)
            np.testing.assert_allclose(xyz[7, 11], one, rtol=1e-14)


def test_hosek_wilkie_coefficient_copies_agree():
    if not (os.path.exists(hr.REPO_CSV) and os.path.exists(hr.SHARED_CSV)):
        pytest.skip("needs both the embedded and the shared coefficient table")
    a, b = hr.load_coefficients(hr.REPO_CSV), hr.load_coefficients(hr.SHARED_CSV)
    for c in hr.CHANNELS:
        np.testing.assert_array_equal(a[c][0], b[c][0])
        np.testing.assert_array_equal(a[c][1], b[c][1])


def test_hosek_wilkie_rejects_out_of_domain():
    with pytest.raises(ValueError):
        hr.hosek_xyz(0.1, 0.2, 0.5, 0.5, 0.2)
    with pytest.raises(ValueError):
        hr.hosek_xyz(0.1, 0.2, 0.5, 10.5, 0.2)
    with pytest.raises(ValueError):
        hr.hosek_xyz(0.1, 0.2, 0.5, 3.0, 1.5)


def test_preetham_F_Y_finite_and_positive():
    theta = np.radians(np.linspace(0.0, 89.0, 45))[:, None]
    gamma = np.radians(np.linspace(0.0, 180.0, 91))[None, :]
    for T in np.linspace(hr.PREETHAM_T_MIN, hr.PREETHAM_T_MAX, 24):
        F = hr.preetham_F_Y(theta, gamma, T)
        assert F.shape == (45, 91)
        assert np.all(np.isfinite(F)) and np.all(F > 0), T
    # The 4-digit Y row of docs/equations.md §2 at T = 2 (A = 0.1787T − 1.4630, ...).
    assert hr.preetham_coefficients_Y(2.0) == pytest.approx((-1.1056, -0.2833, 5.2797, -2.3359, 0.2363), abs=1e-12)


def test_kider_preetham_and_hosek_fits_match_documented_numbers():
    pytest.importorskip("scipy")
    pytest.importorskip("pvlib")
    import kider_reference as kr

    files = kr.capture_files()
    assert len(files) == 15
    p = [kr.fit_capture(f, "preetham") for f in files]
    h = [kr.fit_capture(f, "hosek-wilkie", 0.2) for f in files]
    Tp = np.array([r["turbidity"] for r in p])
    Th = np.array([r["turbidity"] for r in h])
    rms = np.array([r["rms_log_residual"] for r in p])
    # data/kider/README.md: Preetham T = 2.20 ± 0.03 over the 15 captures, RMS log residual 0.11–0.17.
    assert abs(Tp.mean() - 2.20) <= 0.01 and Tp.std(ddof=1) <= 0.04
    assert rms.min() >= 0.105 and rms.max() <= 0.175
    # docs/equations.md §6: Hosek–Wilkie (albedo 0.2) T ≈ 5.4 ± 0.3.
    assert abs(Th.mean() - 5.4) <= 0.05 and Th.std(ddof=1) <= 0.4
    # README: the SPA azimuth is off by 7–17° (our fitted offsets: about −6° to −17.5°).
    dphi = np.array([r["azimuth_offset_deg"] for r in p + h])
    assert np.all(np.abs(dphi) >= 5.0) and np.all(np.abs(dphi) <= 18.0)


def test_preetham_equivalent_of_hosek_wilkie_skies():
    pytest.importorskip("scipy")
    import kider_reference as kr

    # docs/equations.md §6 prints about 1.89, 1.93, 1.99, 2.09, 2.26 for T_HW = 2, 3, 4, 6, 8 (sun zenith 35°,
    # albedo 0.3). Those are reproduced (±0.01) by the Eq. 9 zenith-ratio residual; the log-residual
    # free-scale fit the SPEC names gives 1.88, 1.95, 2.04, 2.21, 2.49 (same at low T, higher at high T).
    spec = {2: 1.89, 3: 1.93, 4: 1.99, 6: 2.09, 8: 2.26}
    log_fit = {2: 1.881, 3: 1.945, 4: 2.040, 6: 2.208, 8: 2.485}
    for T_hw, expected in spec.items():
        z = kr.preetham_equivalent_turbidity(T_hw, np.radians(35.0), 0.3, residual="zenith-ratio")
        assert abs(z - expected) <= 0.01, (T_hw, z)
        t = kr.preetham_equivalent_turbidity(T_hw, np.radians(35.0), 0.3)
        assert abs(t - log_fit[T_hw]) <= 0.005, (T_hw, t)
