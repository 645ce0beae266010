"""Independent reference fits of the sky models to the Kider et al. 2014 measured skies (2013-05-27).

numpy / scipy / pvlib only; the library (`aerial`) is not imported. The models come from
:mod:`hosek_reference` (Preetham/Perez Y of docs/equations.md §2 with the 4-digit coefficients, Hosek–Wilkie 2012
of docs/equations.md §6).

Fit (one capture, :func:`fit_capture`):

* sun position from the capture's UTC time (``tests/data/kider/manifest.csv``) at the site of the
  README (42.443449 N, 76.481962 W, 250 m) with ``pvlib.solarposition.get_solarposition(...,
  method='nrel_numpy')``; we use the refraction-corrected ``apparent_zenith`` and ``azimuth``
  (clockwise from north, the convention of the CSV's ``azimuth_deg``);
* residual_i = log(k·F(θ_i, γ_i; T)) − log(Y_i), with F the model's distribution (Preetham: Perez F;
  Hosek–Wilkie: F·L_M of the Y channel at solar elevation 90° − zenith and the given albedo; the
  model's absolute scale and Y_z / F(0, θ_s) are absorbed by k);
* free parameters log k, Δφ (degrees, added to the SPA azimuth; the sun zenith stays SPA's) and T,
  bounded to the model's domain (Preetham [1.7, 25], Hosek–Wilkie [1, 10]);
* sample 0 is dropped (systematically wrong, README) and so are directions within 10° of the
  offset sun; samples with Y <= 0 would be dropped too (none on this day);
* deterministic multi-start: a grid over Δφ in [−30°, +30°] step 2° × 12 turbidities, each with the
  closed-form best log k (mean of the log ratio) and the sun mask of that Δφ; the best mean squared
  residual wins; then ``scipy.optimize.least_squares`` (trust-region reflective, **linear loss**, i.e.
  plain least squares in log space) from there with the sun mask of the start Δφ held fixed (the mask
  is not differentiable); if the mask at the solution differs, it is recomputed and the solve repeated
  (at most 5 times).
"""

import csv
import os

import numpy as np
from scipy.optimize import least_squares

import hosek_reference as hr

_HERE = os.path.dirname(os.path.abspath(__file__))
REPO_ROOT = os.path.abspath(os.path.join(_HERE, "..", "..", ".."))
DATA_DIR = os.path.join(REPO_ROOT, "tests", "data", "kider")

SITE_LATITUDE = 42.443449
SITE_LONGITUDE = -76.481962
SITE_ALTITUDE_M = 250.0

SUN_EXCLUSION_DEG = 10.0
DPHI_GRID_DEG = np.arange(-30.0, 30.0 + 1e-9, 2.0)
N_T_GRID = 12

MODEL_DOMAINS = {"preetham": (hr.PREETHAM_T_MIN, hr.PREETHAM_T_MAX), "hosek-wilkie": (hr.T_MIN, hr.T_MAX)}


def capture_files(data_dir=DATA_DIR):
    """Capture CSV paths in time order."""
    return [os.path.join(data_dir, name) for name in sorted(_manifest(data_dir))]


def _manifest(data_dir):
    with open(os.path.join(data_dir, "manifest.csv"), newline="") as f:
        return {row["file"]: row["utc"] for row in csv.DictReader(f)}


def capture_utc(path):
    """UTC time (ISO 8601 string) of a capture, from the manifest beside it."""
    data_dir, name = os.path.split(os.path.abspath(path))
    return _manifest(data_dir)[name]


def load_capture(path):
    """dict of numpy arrays: index, azimuth_deg (clockwise from north), zenith_deg, X, Y, Z."""
    cols = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            for k, v in row.items():
                if k in ("index", "azimuth_deg", "zenith_deg", "X", "Y", "Z"):
                    cols.setdefault(k, []).append(float(v))
    out = {k: np.array(v) for k, v in cols.items()}
    out["index"] = out["index"].astype(int)
    return out


def sun_position(utc_iso):
    """(apparent zenith°, azimuth° clockwise from north) at the Kider site, NREL SPA via pvlib."""
    import pandas as pd
    import pvlib

    t = pd.DatetimeIndex([pd.Timestamp(utc_iso)])
    sp = pvlib.solarposition.get_solarposition(t, SITE_LATITUDE, SITE_LONGITUDE, altitude=SITE_ALTITUDE_M,
                                               method="nrel_numpy")
    return float(sp["apparent_zenith"].iloc[0]), float(sp["azimuth"].iloc[0])


def _model_log_F(model, albedo, sun_zenith_rad):
    """Return f(theta, gamma, T) -> log of the model's relative luminance (scale-free)."""
    if model == "preetham":
        def f(theta, gamma, T):
            return np.log(np.clip(hr.preetham_F_Y(theta, gamma, T), 1e-300, None))
    elif model == "hosek-wilkie":
        eta = np.pi / 2 - sun_zenith_rad

        def f(theta, gamma, T):
            return np.log(np.clip(hr.hosek_luminance(theta, gamma, eta, T, albedo), 1e-300, None))
    else:
        raise ValueError("model must be 'preetham' or 'hosek-wilkie', not %r" % (model,))
    return f


def t_grid(model):
    lo, hi = MODEL_DOMAINS[model]
    if model == "preetham":
        return np.geomspace(lo, hi, N_T_GRID)  # the interesting range is near the low end
    return np.linspace(lo, hi, N_T_GRID)


def fit_sky(theta, azimuth, logY, sun_zenith_rad, sun_azimuth_rad, model="preetham", albedo=0.2,
            fit_azimuth=True, exclusion_deg=SUN_EXCLUSION_DEG):
    """Log-luminance fit of one sky. Angles in radians (azimuth clockwise from north).

    Returns dict: turbidity, azimuth_offset_deg, log_k, rms_log_residual, n_used, success.
    """
    logF = _model_log_F(model, albedo, sun_zenith_rad)
    lo, hi = MODEL_DOMAINS[model]
    excl = np.radians(exclusion_deg)

    def gamma_of(dphi_deg):
        return hr.angle_between(theta, azimuth, sun_zenith_rad, sun_azimuth_rad + np.radians(dphi_deg))

    def mask_of(dphi_deg):
        return gamma_of(dphi_deg) >= excl

    # Deterministic multi-start grid, best log k in closed form.
    best = None
    dphis = DPHI_GRID_DEG if fit_azimuth else np.array([0.0])
    for dphi in dphis:
        g = gamma_of(dphi)
        m = g >= excl
        for T in t_grid(model):
            d = logF(theta[m], g[m], T) - logY[m]
            logk = -np.mean(d)
            mse = np.mean((d + logk) ** 2)
            if best is None or mse < best[0]:
                best = (mse, logk, dphi, T)
    _, logk0, dphi0, T0 = best

    x = np.array([logk0, dphi0, T0]) if fit_azimuth else np.array([logk0, T0])
    mask = mask_of(dphi0)
    res = None
    for _ in range(5):
        th, az, ly = theta[mask], azimuth[mask], logY[mask]

        def residuals(p):
            if fit_azimuth:
                logk, dphi, T = p
            else:
                (logk, T), dphi = p, 0.0
            g = hr.angle_between(th, az, sun_zenith_rad, sun_azimuth_rad + np.radians(dphi))
            return logk + logF(th, g, T) - ly

        if fit_azimuth:
            bounds = ([-np.inf, -60.0, lo], [np.inf, 60.0, hi])
        else:
            bounds = ([-np.inf, lo], [np.inf, hi])
        x = np.clip(x, np.array(bounds[0]) + 0.0, np.array(bounds[1]))
        res = least_squares(residuals, x, bounds=bounds, loss="linear", method="trf", x_scale="jac",
                            xtol=1e-12, ftol=1e-12, gtol=1e-12)
        x = res.x
        dphi = x[1] if fit_azimuth else 0.0
        new_mask = mask_of(dphi)
        if np.array_equal(new_mask, mask):
            break
        mask = new_mask
    r = res.fun
    return {
        "turbidity": float(x[-1]),
        "azimuth_offset_deg": float(x[1]) if fit_azimuth else 0.0,
        "log_k": float(x[0]),
        "rms_log_residual": float(np.sqrt(np.mean(r * r))),
        "n_used": int(r.size),
        "success": bool(res.success),
    }


def fit_capture(path, model="preetham", albedo=0.2):
    """Fit one Kider capture; see the module docstring for the method.

    Returns dict: turbidity, azimuth_offset_deg, log_k, rms_log_residual, n_used, sun_zenith_deg,
    sun_azimuth_deg (SPA's, before the offset), success.
    """
    cap = load_capture(path)
    sun_zen_deg, sun_azi_deg = sun_position(capture_utc(path))
    keep = (cap["index"] != 0) & (cap["Y"] > 0)
    theta = np.radians(cap["zenith_deg"][keep])
    azimuth = np.radians(cap["azimuth_deg"][keep])
    logY = np.log(cap["Y"][keep])
    out = fit_sky(theta, azimuth, logY, np.radians(sun_zen_deg), np.radians(sun_azi_deg), model=model,
                  albedo=albedo)
    out["sun_zenith_deg"] = sun_zen_deg
    out["sun_azimuth_deg"] = sun_azi_deg
    return out


# --------------------------------------------------------------------------------------------------
# Preetham turbidity equivalent to a Hosek–Wilkie sky.

def fibonacci_hemisphere(n=204, max_zenith_deg=85.0):
    """n directions (zenith, azimuth; radians) spread evenly over the cap zenith < max_zenith_deg.

    Equal-area Fibonacci lattice: cos θ uniform on [cos θ_max, 1], azimuth advanced by the golden angle.
    """
    i = np.arange(n) + 0.5
    zmin = np.cos(np.radians(max_zenith_deg))
    cos_t = 1.0 - i / n * (1.0 - zmin)
    theta = np.arccos(cos_t)
    azimuth = np.mod(i * np.pi * (3.0 - np.sqrt(5.0)), 2.0 * np.pi)
    return theta, azimuth


def preetham_equivalent_fit(T_hw, sun_zenith_rad, albedo, n=204, max_zenith_deg=85.0, residual="log"):
    """Details of :func:`preetham_equivalent_turbidity`: dict turbidity, rms, n_used (+ log_k for "log").

    residual="log" (default, the method docs/equations.md §6 names): log(k·F_P(θ, γ; T)) − log(Y_HW), free scale k,
    exactly as :func:`fit_sky` with the sun known (no azimuth offset).
    residual="zenith-ratio": the Eq. 9 form of docs/equations.md §3, F_P(θ, γ; T)/F_P(0, θ_s; T) − Y_HW(θ, γ)/Y_HW(0, θ_s),
    linear, no free scale. Kept because it is the variant that reproduces the docs/equations.md §6 numbers
    (1.89, 1.93, 1.99, 2.09, 2.26) to about ±0.01; the log fit gives higher values at large T.
    """
    theta, azimuth = fibonacci_hemisphere(n, max_zenith_deg)
    sun_az = 0.0
    eta = np.pi / 2 - sun_zenith_rad
    gamma = hr.angle_between(theta, azimuth, sun_zenith_rad, sun_az)
    Y = hr.hosek_luminance(theta, gamma, eta, T_hw, albedo)
    if residual == "log":
        return fit_sky(theta, azimuth, np.log(Y), sun_zenith_rad, sun_az, model="preetham", fit_azimuth=False)
    if residual != "zenith-ratio":
        raise ValueError("residual must be 'log' or 'zenith-ratio', not %r" % (residual,))
    m = gamma >= np.radians(SUN_EXCLUSION_DEG)
    th, g = theta[m], gamma[m]
    target = Y[m] / hr.hosek_luminance(0.0, sun_zenith_rad, eta, T_hw, albedo)
    lo, hi = MODEL_DOMAINS["preetham"]

    def res(p):
        return hr.preetham_F_Y(th, g, p[0]) / hr.preetham_F_Y(0.0, sun_zenith_rad, p[0]) - target

    T0 = min(t_grid("preetham"), key=lambda T: float(np.sum(res([T]) ** 2)))
    r = least_squares(res, [T0], bounds=([lo], [hi]), loss="linear", method="trf", xtol=1e-12, ftol=1e-12,
                      gtol=1e-12)
    return {"turbidity": float(r.x[0]), "rms": float(np.sqrt(np.mean(r.fun ** 2))), "n_used": int(r.fun.size),
            "success": bool(r.success)}


def preetham_equivalent_turbidity(T_hw, sun_zenith_rad, albedo, n=204, max_zenith_deg=85.0, residual="log"):
    """Preetham T that best fits (log luminance, free scale, sun known) a Hosek–Wilkie Y sky.

    The Hosek–Wilkie Y sky at T_hw / albedo is sampled on an equal-area Fibonacci lattice of `n`
    directions with zenith < 85°; directions within 10° of the sun are excluded (201 remain for the
    default n = 204 at sun zenith 35°). See :func:`preetham_equivalent_fit` for `residual`.
    """
    return preetham_equivalent_fit(T_hw, sun_zenith_rad, albedo, n, max_zenith_deg, residual)["turbidity"]


def _report():
    rows = []
    for path in capture_files():
        p = fit_capture(path, "preetham")
        h = fit_capture(path, "hosek-wilkie", 0.2)
        rows.append((os.path.basename(path), p, h))
        print("%s  sun z %.2f a %.2f | P: T %.3f dphi %+.2f rms %.3f n %d | HW: T %.3f dphi %+.2f rms %.3f n %d"
              % (os.path.basename(path)[11:16], p["sun_zenith_deg"], p["sun_azimuth_deg"], p["turbidity"],
                 p["azimuth_offset_deg"], p["rms_log_residual"], p["n_used"], h["turbidity"],
                 h["azimuth_offset_deg"], h["rms_log_residual"], h["n_used"]))
    for key, label in ((1, "Preetham"), (2, "Hosek-Wilkie a=0.2")):
        T = np.array([r[key]["turbidity"] for r in rows])
        print("%s: T mean %.3f sd %.3f; rms %.3f..%.3f" % (
            label, T.mean(), T.std(ddof=1), min(r[key]["rms_log_residual"] for r in rows),
            max(r[key]["rms_log_residual"] for r in rows)))
    for a in (0.0, 0.5):
        T = np.array([fit_capture(pth, "hosek-wilkie", a)["turbidity"] for pth in capture_files()])
        print("Hosek-Wilkie a=%.1f: T mean %.3f sd %.3f" % (a, T.mean(), T.std(ddof=1)))
    for T_hw in (2, 3, 4, 6, 8):
        d = preetham_equivalent_fit(T_hw, np.radians(35.0), 0.3)
        z = preetham_equivalent_fit(T_hw, np.radians(35.0), 0.3, residual="zenith-ratio")
        print("HW T=%g -> Preetham T %.3f (log, rms %.3f, n %d); %.3f (zenith-ratio, rms %.4f)" % (
            T_hw, d["turbidity"], d["rms_log_residual"], d["n_used"], z["turbidity"], z["rms"]))


if __name__ == "__main__":
    _report()
