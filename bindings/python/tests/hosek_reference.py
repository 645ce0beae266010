"""Independent numpy references for the two sky models: Hosek–Wilkie 2012 (CIE XYZ) and Preetham/Perez (Y).

Written from docs/equations.md §2 and §6 (and the Hosek & Wilkie 2012 paper, ACM TOG 31(4), Eq. 9), not from the
library's C++ code and not from the authors' published C code. Only numpy is needed; the library
(`aerial`) is not imported, so this module is usable on its own as a test oracle.

Hosek–Wilkie (docs/equations.md §6), per channel C in {X, Y, Z}:

    L_C(θ, γ) = F_C(θ, γ) · L_M,C
    F(θ, γ)   = (1 + A·exp(B / (cos θ + 0.01))) · (C + D·exp(E·γ) + F·cos²γ + G·χ(H, γ) + I·√cos θ)
    χ(g, α)   = (1 + cos²α) / (1 + g² − 2g·cos α)^{3/2}

θ view zenith, γ view–sun angle, η solar elevation. Each of the nine parameters and L_M is a quintic
Bézier over 6 control points (weights 1, 5, 10, 10, 5, 1) in x = (η / (π/2))^{1/3}; the nine stored
numbers per control point are in the order A B C D E F G I H (index 7 = √cos θ weight, index 8 = g of χ).
Turbidity is linear between ⌊T⌋ and ⌊T⌋ + 1 (T in [1, 10]; T = 10 uses the T = 10 table alone),
albedo linear between the albedo-0 and albedo-1 tables.

Coefficient file (CSV with columns array,index,value; '#' comment lines): the library embeds it at
``core/sky/data/hosek_wilkie_xyz.csv``, read from there (docs/equations.md §6). Layout (from the CSV header):
``sky_<C>``: [albedo 0..1][turbidity 1..10][6 control points][9 parameters] = 1080 values;
``radiance_<C>``: [albedo 0..1][turbidity 1..10][6 control points] = 120 values.
"""

import csv
import functools
import os

import numpy as np

_HERE = os.path.dirname(os.path.abspath(__file__))
REPO_ROOT = os.path.abspath(os.path.join(_HERE, "..", "..", ".."))

#: Where the library embeds the coefficient table.
REPO_CSV = os.path.join(REPO_ROOT, "core", "sky", "data", "hosek_wilkie_xyz.csv")
#: The shared copy (same content) used until the embedded one exists.
SHARED_CSV = os.path.abspath(os.path.join(REPO_ROOT, "..", "shared", "data", "hosek", "hosek_wilkie_xyz.csv"))

CHANNELS = ("X", "Y", "Z")
N_ALBEDO, N_TURBIDITY, N_CONTROL, N_PARAMS = 2, 10, 6, 9
T_MIN, T_MAX = 1.0, 10.0

#: Stored order of the nine parameters per control point (docs/equations.md §6).
PARAM_ORDER = ("A", "B", "C", "D", "E", "F", "G", "I", "H")

_BEZIER_WEIGHTS = np.array([1.0, 5.0, 10.0, 10.0, 5.0, 1.0])


def default_csv_path():
    """The repository's embedded table if present, else the shared copy."""
    if os.path.exists(REPO_CSV):
        return REPO_CSV
    return SHARED_CSV


@functools.lru_cache(maxsize=None)
def _load_cached(path):
    arrays = {}
    with open(path, newline="") as f:
        rows = (line for line in f if line.strip() and not line.lstrip().startswith("#"))
        reader = csv.DictReader(rows)
        for row in reader:
            arrays.setdefault(row["array"], []).append((int(row["index"]), float(row["value"])))
    out = {}
    for name, pairs in arrays.items():
        pairs.sort()
        idx = np.array([p[0] for p in pairs])
        if not np.array_equal(idx, np.arange(len(idx))):
            raise ValueError("%s: array %s has non-contiguous indices" % (path, name))
        out[name] = np.array([p[1] for p in pairs])
    tables = {}
    for c in CHANNELS:
        sky = out["sky_" + c]
        rad = out["radiance_" + c]
        if sky.size != N_ALBEDO * N_TURBIDITY * N_CONTROL * N_PARAMS or rad.size != N_ALBEDO * N_TURBIDITY * N_CONTROL:
            raise ValueError("%s: unexpected sizes for channel %s" % (path, c))
        tables[c] = (sky.reshape(N_ALBEDO, N_TURBIDITY, N_CONTROL, N_PARAMS),
                     rad.reshape(N_ALBEDO, N_TURBIDITY, N_CONTROL))
    return tables


def load_coefficients(path=None):
    """Return {channel: (sky[2,10,6,9], radiance[2,10,6])} read from the CSV at `path`."""
    return _load_cached(os.path.abspath(path or default_csv_path()))


def model_parameters(sun_elevation_rad, turbidity, albedo, path=None):
    """Interpolated model state per channel: {C: (params[9] in stored order A B C D E F G I H, L_M)}."""
    eta = float(sun_elevation_rad)
    T = float(turbidity)
    a = float(albedo)
    if not (T_MIN <= T <= T_MAX):
        raise ValueError("turbidity %g outside the Hosek–Wilkie domain [1, 10]" % T)
    if not (0.0 <= a <= 1.0):
        raise ValueError("albedo %g outside [0, 1]" % a)
    if not (0.0 <= eta <= np.pi / 2):
        raise ValueError("solar elevation %g rad outside [0, π/2]" % eta)
    x = (eta / (np.pi / 2)) ** (1.0 / 3.0)
    k = np.arange(N_CONTROL)
    basis = _BEZIER_WEIGHTS * (1.0 - x) ** (5 - k) * x ** k  # (6,)

    t_lo = int(np.floor(T))
    frac = T - t_lo
    # Turbidity tables are 1-based in T: table index t - 1.
    t_weights = [(t_lo - 1, 1.0 - frac)]
    if t_lo < N_TURBIDITY and frac > 0.0:
        t_weights.append((t_lo, frac))
    a_weights = [(0, 1.0 - a), (1, a)]

    tables = load_coefficients(path)
    out = {}
    for c in CHANNELS:
        sky, rad = tables[c]
        params = np.zeros(N_PARAMS)
        lm = 0.0
        for ai, wa in a_weights:
            for ti, wt in t_weights:
                w = wa * wt
                if w == 0.0:
                    continue
                params += w * (basis @ sky[ai, ti])  # (6,) @ (6, 9)
                lm += w * float(basis @ rad[ai, ti])
        out[c] = (params, lm)
    return out


def hosek_F(params, theta_rad, gamma_rad):
    """The Hosek–Wilkie distribution F(θ, γ) for one parameter set in stored order A B C D E F G I H."""
    A, B, C, D, E, F, G, I, H = params
    theta = np.asarray(theta_rad, dtype=float)
    gamma = np.asarray(gamma_rad, dtype=float)
    cos_t = np.cos(theta)
    cos_g = np.cos(gamma)
    chi = (1.0 + cos_g * cos_g) / (1.0 + H * H - 2.0 * H * cos_g) ** 1.5
    return (1.0 + A * np.exp(B / (cos_t + 0.01))) * (
        C + D * np.exp(E * gamma) + F * cos_g * cos_g + G * chi + I * np.sqrt(np.clip(cos_t, 0.0, None)))


def hosek_xyz(theta_rad, gamma_rad, sun_elevation_rad, turbidity, albedo, path=None):
    """F_C(θ, γ)·L_M,C for C = X, Y, Z; shape broadcast(θ, γ) + (3,).

    θ view zenith, γ view–sun angle (radians, vectorised), η solar elevation (radians, scalar),
    turbidity in [1, 10], albedo in [0, 1]. Units: the table's (×683 for cd/m² on Y, per docs/equations.md §6).
    """
    state = model_parameters(sun_elevation_rad, turbidity, albedo, path)
    theta, gamma = np.broadcast_arrays(np.asarray(theta_rad, dtype=float), np.asarray(gamma_rad, dtype=float))
    return np.stack([hosek_F(state[c][0], theta, gamma) * state[c][1] for c in CHANNELS], axis=-1)


def hosek_luminance(theta_rad, gamma_rad, sun_elevation_rad, turbidity, albedo, path=None):
    """Y channel of :func:`hosek_xyz` (only the Y tables are evaluated)."""
    params, lm = model_parameters(sun_elevation_rad, turbidity, albedo, path)["Y"]
    return hosek_F(params, theta_rad, gamma_rad) * lm


# --------------------------------------------------------------------------------------------------
# Preetham / Perez luminance distribution, docs/equations.md §2 (Eq. 6), Y row with the 4-digit coefficients.

#: (slope, intercept) of A..E for the Y channel, 4-digit table of docs/equations.md §2.
PREETHAM_Y_COEFFS = (
    (0.1787, -1.4630),   # A
    (-0.3554, 0.4275),   # B
    (-0.0227, 5.3251),   # C
    (0.1206, -2.5771),   # D
    (-0.0670, 0.3703),   # E
)
PREETHAM_T_MIN, PREETHAM_T_MAX = 1.7, 25.0


def preetham_coefficients_Y(turbidity):
    """(A, B, C, D, E) of the Perez function for luminance at turbidity T (4-digit table)."""
    T = float(turbidity)
    return tuple(s * T + i for s, i in PREETHAM_Y_COEFFS)


def perez_F(theta_rad, gamma_rad, coeffs):
    """Perez: F(θ, γ) = (1 + A·exp(B / cos θ)) · (1 + C·exp(D·γ) + E·cos²γ), views above the horizon."""
    A, B, C, D, E = coeffs
    theta = np.asarray(theta_rad, dtype=float)
    gamma = np.asarray(gamma_rad, dtype=float)
    cos_g = np.cos(gamma)
    return (1.0 + A * np.exp(B / np.cos(theta))) * (1.0 + C * np.exp(D * gamma) + E * cos_g * cos_g)


def preetham_F_Y(theta_rad, gamma_rad, turbidity):
    """Perez F for the Y channel at turbidity T (docs/equations.md §2, 4-digit coefficients)."""
    return perez_F(theta_rad, gamma_rad, preetham_coefficients_Y(turbidity))


def preetham_relative_luminance(theta_rad, gamma_rad, sun_zenith_rad, turbidity):
    """Y(θ, γ) / Y_z = F(θ, γ) / F(0, θ_s) (Eq. 6 without the zenith luminance)."""
    return preetham_F_Y(theta_rad, gamma_rad, turbidity) / preetham_F_Y(0.0, sun_zenith_rad, turbidity)


# --------------------------------------------------------------------------------------------------
# Geometry helper shared by the Kider reference.

def angle_between(zen1_rad, azi1_rad, zen2_rad, azi2_rad):
    """Great-circle angle between two directions given as (zenith, azimuth) in radians."""
    c = (np.cos(zen1_rad) * np.cos(zen2_rad)
         + np.sin(zen1_rad) * np.sin(zen2_rad) * np.cos(np.asarray(azi1_rad) - np.asarray(azi2_rad)))
    return np.arccos(np.clip(c, -1.0, 1.0))


#: docs/equations.md §6 check table: (θ°, γ°, η°, T, albedo, X, Y, Z), values printed to 6 significant digits.
SPEC_CHECK_VALUES = (
    (0.0, 0.0, 55.0, 2.0, 0.0, "7.38645", "7.71088", "11.8429"),
    (60.0, 40.0, 35.0, 3.0, 0.3, "8.98297", "9.58196", "16.0395"),
    (80.0, 120.0, 55.0, 6.5, 0.5, "17.1421", "18.321", "29.5004"),
    (30.0, 10.0, 10.0, 9.2, 1.0, "21.0889", "21.4061", "15.3827"),
    (45.0, 90.0, 80.0, 1.0, 0.2, "4.6439", "4.74702", "10.2883"),
)
