"""Shared test helpers: the exports a test needs (a missing one fails the test) and an
independent numpy model of docs/equations.md §1 and Eq. 17.

Nothing here calls the library for physics: the constants and formulas are re-typed from
docs/equations.md §1 and §4 (paper Eq. 3, 4, 10–14, 17) and the spectral tables are read from
core/spectral/data with numpy, so a wrong constant or a wrong integration in libaerial shows.
"""

import os

import numpy as np
import pytest

import aerial

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
SPECTRAL_DATA = os.path.join(REPO, "core", "spectral", "data")


def missing_exports(symbols):
    """The symbols, of those given, that the loaded libaerial does not export."""
    return [s for s in symbols if not aerial.has_symbol(s)]


def requires(*symbols):
    """The exports a test needs. A missing one FAILS the test (conftest.py's setup hook names the
    missing symbols): a dropped export is a failure, never a skip. Use as a decorator or
    as a module's `pytestmark`."""
    return pytest.mark.aerial_requires(*symbols)


def require_exports(*symbols):
    """In a test body: fail, naming them, unless libaerial exports every symbol."""
    missing = missing_exports(symbols)
    if missing:
        pytest.fail("libaerial does not export: " + ", ".join(missing), pytrace=False)


# ------------------------------------------------------------------------------------------------
# Spectral tables
# ------------------------------------------------------------------------------------------------
CAMERA_FILES = {
    "canon-eos-5d-mark-ii": "camera_canon_eos_5d_mark_ii_rawtoaces_380_780_5nm.csv",
    "nikon-d5100": "camera_nikon_5100_npl_380_780_5nm.csv",
}


def read_csv(name):
    """Numeric columns of a data CSV ('#' comments, one header row)."""
    return np.loadtxt(os.path.join(SPECTRAL_DATA, name), delimiter=",", comments="#", ndmin=2,
                      encoding="utf-8", **_skip_header(name))


def _skip_header(name):
    with open(os.path.join(SPECTRAL_DATA, name), encoding="utf-8") as f:
        for i, line in enumerate(f):
            if not line.startswith("#"):
                return {"skiprows": i + 1}
    raise ValueError(name + ": no header")


def camera_curves(camera):
    t = read_csv(CAMERA_FILES[camera])
    return t[:, 0], t[:, 1:4]


def preetham_K(wavelength_nm):
    t = read_csv("preetham_K_v4_300_800_1nm.csv")
    return np.interp(wavelength_nm, t[:, 0], t[:, 1])


# ------------------------------------------------------------------------------------------------
# docs/equations.md §1 scattering, re-implemented
# ------------------------------------------------------------------------------------------------
N_AIR = 1.0003            # n
N_MOLECULES = 2.545e25    # N, m⁻³
P_DEPOL = 0.035           # p_n
H_R = 7994.0              # m
H_M = 1200.0              # m
K_R = 0.0141 / 0.013563   # Morales 2014 Rayleigh correction (Eq. 11)
K_M = 0.0092              # Morales 2014 Mie factor (Eq. 13)
NU = 4.0                  # Junge exponent


def beta_rayleigh(wavelength_nm, height_m, model):
    lam = np.asarray(wavelength_nm, dtype=np.float64) * 1e-9
    b = (8 * np.pi ** 3 * (N_AIR ** 2 - 1) ** 2 / (3 * N_MOLECULES * lam ** 4)
         * (6 + 3 * P_DEPOL) / (6 - 7 * P_DEPOL) * np.exp(-height_m / H_R))
    return b * K_R if model == "morales2014" else b


def mie_c(turbidity, model):
    if model == "morales2014":
        return (0.65 * turbidity - 0.65) * 1e-16
    if model == "zhao":
        return (0.6544 * turbidity - 0.6510) * 1e-18
    if model == "preetham1999":
        return (0.6544 * turbidity - 0.6510) * 1e-16
    raise ValueError(model)


def beta_mie(wavelength_nm, turbidity, height_m, model):
    wl = np.asarray(wavelength_nm, dtype=np.float64)
    lam = wl * 1e-9
    k = K_M if model == "morales2014" else preetham_K(wl)
    return (0.434 * mie_c(turbidity, model) * np.pi * (2 * np.pi / lam) ** (NU - 2) * k
            * np.exp(-height_m / H_M))


def optical_depth(beta_h0, scale_height_m, distance_m, elevation_rad):
    """t(s) = β(h0)·H·(1 − exp(−s·sin α / H)) / sin α; β(h0)·s at α = 0 (docs/equations.md §1)."""
    s = np.asarray(distance_m, dtype=np.float64)
    sa = np.sin(elevation_rad)
    if abs(sa) < 1e-12:
        return np.multiply.outer(s, beta_h0)
    x = np.multiply.outer(s * sa / scale_height_m, np.ones_like(beta_h0))
    return beta_h0 * scale_height_m * (-np.expm1(-x)) / sa


_trapz = getattr(np, "trapezoid", None) or np.trapz


def gamma_numpy(camera, turbidity, height_m, model, distances_m, elevation_rad=0.0):
    """Eq. 17 as a 1 nm trapezoid over 380–780 nm on linearly interpolated sensitivities."""
    wl = np.arange(380.0, 781.0, 1.0)
    cw, cq = camera_curves(camera)
    q = np.stack([np.interp(wl, cw, cq[:, c], left=0.0, right=0.0) for c in range(3)], axis=1)
    br = beta_rayleigh(wl, height_m, model)
    bm = beta_mie(wl, turbidity, height_m, model)
    t = optical_depth(br, H_R, distances_m, elevation_rad) + optical_depth(bm, H_M, distances_m,
                                                                          elevation_rad)
    trans = np.exp(-t)                                  # (S, L)
    num = _trapz(trans[:, :, None] * q[None, :, :], wl, axis=1)   # (S, 3)
    den = _trapz(q, wl, axis=0)                          # (3,)
    return num / den


# ------------------------------------------------------------------------------------------------
# sRGB (IEC 61966-2-1), for the 8-bit render tests
# ------------------------------------------------------------------------------------------------
def srgb_decode(u8):
    c = np.asarray(u8, dtype=np.float64) / 255.0
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def srgb_encode(linear):
    c = np.clip(np.asarray(linear, dtype=np.float64), 0.0, 1.0)
    v = np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)
    return v * 255.0
