"""Atmosphere (turbidity, observer height, scattering model), β_R/β_M, visibility, weather class."""

import ctypes

import numpy as np

from . import _native as N


def model_from_name(name):
    """'morales2014' | 'zhao' | 'preetham1999' → enum value (NotFoundError otherwise)."""
    out = ctypes.c_int32()
    N.call("aerial_scattering_model_from_name", N.encode(name, "name"), ctypes.byref(out))
    return out.value


def model_name(model):
    return N.decode(N.call_value("aerial_scattering_model_name", int(model)))


class Atmosphere:
    """Turbidity T (≥ 1), observer height h0 (m) and scattering model (name or enum value).

    Fields left as None take the library's aerial_atmosphere_defaults() value.
    """

    __slots__ = ("turbidity", "observer_height_m", "model")

    def __init__(self, turbidity=None, observer_height_m=None, model=None):
        self.turbidity = turbidity
        self.observer_height_m = observer_height_m
        self.model = model

    def __repr__(self):
        return "Atmosphere(turbidity=%r, observer_height_m=%r, model=%r)" % (
            self.turbidity, self.observer_height_m, self.model)

    def replace(self, **changes):
        a = Atmosphere(self.turbidity, self.observer_height_m, self.model)
        for k, v in changes.items():
            setattr(a, k, v)
        return a

    def to_c(self):
        c = N.defaults(N.Atmosphere_c, "aerial_atmosphere_defaults")
        if self.turbidity is not None:
            c.turbidity = float(self.turbidity)
        if self.observer_height_m is not None:
            c.observer_height_m = float(self.observer_height_m)
        if self.model is not None:
            c.model = model_from_name(self.model) if isinstance(self.model, str) else int(self.model)
        return c

    @classmethod
    def defaults(cls):
        c = N.defaults(N.Atmosphere_c, "aerial_atmosphere_defaults")
        return cls(c.turbidity, c.observer_height_m, c.model)

    # convenience methods
    def scattering_coefficients(self, wavelength_nm):
        return scattering_coefficients(wavelength_nm, self)

    def visibility_m(self):
        return visibility(self)

    def weather_class(self):
        return weather_class(self)


def as_atmosphere(atmosphere=None, turbidity=None, observer_height_m=None, model=None):
    """An Atmosphere from an Atmosphere, a dict, a number (the turbidity) or None, with overrides."""
    if atmosphere is None:
        a = Atmosphere()
    elif isinstance(atmosphere, Atmosphere):
        a = atmosphere.replace()
    elif isinstance(atmosphere, dict):
        a = Atmosphere(**atmosphere)
    elif isinstance(atmosphere, (int, float, np.floating, np.integer)):
        a = Atmosphere(turbidity=float(atmosphere))
    else:
        raise TypeError("atmosphere: expected an Atmosphere, dict, turbidity number or None, got %r"
                        % (atmosphere,))
    if turbidity is not None:
        a.turbidity = turbidity
    if observer_height_m is not None:
        a.observer_height_m = observer_height_m
    if model is not None:
        a.model = model
    return a


def _c_atmosphere(atmosphere, **kw):
    return as_atmosphere(atmosphere, **kw).to_c()


def scattering_coefficients(wavelength_nm, atmosphere=None, **kw):
    """(β_R, β_M) in m⁻¹ at wavelength_nm (scalar, or an array → two arrays)."""
    c = _c_atmosphere(atmosphere, **kw)
    wl = np.asarray(wavelength_nm, dtype=np.float64)
    br = np.empty(wl.shape)
    bm = np.empty(wl.shape)
    r, m = ctypes.c_double(), ctypes.c_double()
    for idx, w in np.ndenumerate(wl):
        N.call("aerial_scattering_coefficients", ctypes.byref(c), float(w), ctypes.byref(r),
               ctypes.byref(m))
        br[idx], bm[idx] = r.value, m.value
    if wl.ndim == 0:
        return float(br), float(bm)
    return br, bm


def visibility(atmosphere=None, **kw):
    """Meteorological visibility V = 3.912 / β_sc(550 nm), metres."""
    c = _c_atmosphere(atmosphere, **kw)
    v = ctypes.c_double()
    N.call("aerial_visibility_from_turbidity", ctypes.byref(c), ctypes.byref(v))
    return v.value


def turbidity_from_visibility(visibility_m, atmosphere=None, **kw):
    """The T whose visibility (at the atmosphere's height and model) is visibility_m."""
    c = _c_atmosphere(atmosphere, **kw)
    t = ctypes.c_double()
    N.call("aerial_turbidity_from_visibility", ctypes.byref(c), float(visibility_m),
           ctypes.byref(t))
    return t.value


def weather_class(atmosphere=None, **kw):
    """(class index, name) — McCartney's class from β_M(550 nm)."""
    c = _c_atmosphere(atmosphere, **kw)
    k = ctypes.c_int32()
    N.call("aerial_weather_class_of", ctypes.byref(c), ctypes.byref(k))
    return k.value, weather_class_name(k.value)


def weather_class_name(weather_class_index):
    return N.decode(N.call_value("aerial_weather_class_name", int(weather_class_index)))


__all__ = ["Atmosphere", "as_atmosphere", "model_from_name", "model_name",
           "scattering_coefficients", "visibility", "turbidity_from_visibility", "weather_class",
           "weather_class_name"]
