"""Atmosphere (turbidity, observer height, scattering model), β_R/β_M, visibility, weather class."""

from __future__ import annotations

import ctypes
from typing import Any, Mapping, Optional, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike

from . import _native as N
from ._keywords import check_keywords

_ATMOSPHERE_FIELDS = ("turbidity", "observer_height_m", "model")


def model_from_name(name: str) -> int:
    """'morales2014' | 'zhao' | 'preetham1999' → enum value (NotFoundError otherwise)."""
    out = ctypes.c_int32()
    N.call("aerial_scattering_model_from_name", N.encode(name, "name"), ctypes.byref(out))
    return out.value


def model_name(model: int) -> Optional[str]:
    return N.decode(N.call_value("aerial_scattering_model_name", int(model)))


class Atmosphere:
    """Turbidity T (≥ 1), observer height h0 (m) and scattering model (name or enum value).

    Fields left as None take the library's aerial_atmosphere_defaults() value.
    """

    __slots__ = ("turbidity", "observer_height_m", "model")

    def __init__(self, turbidity: Optional[float] = None,
                 observer_height_m: Optional[float] = None,
                 model: Union[str, int, None] = None) -> None:
        self.turbidity = turbidity
        self.observer_height_m = observer_height_m
        self.model = model

    def __repr__(self) -> str:
        return "Atmosphere(turbidity=%r, observer_height_m=%r, model=%r)" % (
            self.turbidity, self.observer_height_m, self.model)

    def replace(self, **changes: Any) -> "Atmosphere":
        """A copy with some fields changed (turbidity=, observer_height_m=, model=)."""
        check_keywords("Atmosphere.replace", changes, _ATMOSPHERE_FIELDS)
        a = Atmosphere(self.turbidity, self.observer_height_m, self.model)
        for k, v in changes.items():
            setattr(a, k, v)
        return a

    def to_c(self) -> Any:
        c = N.defaults(N.Atmosphere_c, "aerial_atmosphere_defaults")
        if self.turbidity is not None:
            c.turbidity = float(self.turbidity)
        if self.observer_height_m is not None:
            c.observer_height_m = float(self.observer_height_m)
        if self.model is not None:
            c.scattering_model = (model_from_name(self.model) if isinstance(self.model, str)
                                  else int(self.model))
        return c

    @classmethod
    def defaults(cls) -> "Atmosphere":
        c = N.defaults(N.Atmosphere_c, "aerial_atmosphere_defaults")
        return cls(c.turbidity, c.observer_height_m, c.scattering_model)

    # convenience methods
    def scattering_coefficients(self, wavelength_nm: ArrayLike) -> Tuple[Any, Any]:
        return scattering_coefficients(wavelength_nm, self)

    def visibility_m(self) -> float:
        return visibility(self)

    def weather_class(self) -> Tuple[int, Optional[str]]:
        return weather_class(self)


AtmosphereLike = Union[Atmosphere, Mapping[str, Any], float, None]
"""What an `atmosphere` argument takes: an Atmosphere, a dict of its fields, a turbidity, None."""


def as_atmosphere(atmosphere: Any = None, turbidity: Optional[float] = None,
                  observer_height_m: Optional[float] = None,
                  model: Union[str, int, None] = None) -> Atmosphere:
    """An Atmosphere from an Atmosphere, a dict, a number (the turbidity) or None, with overrides."""
    if atmosphere is None:
        a = Atmosphere()
    elif isinstance(atmosphere, Atmosphere):
        a = atmosphere.replace()
    elif isinstance(atmosphere, Mapping):
        check_keywords("Atmosphere", atmosphere, _ATMOSPHERE_FIELDS)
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


def _c_atmosphere(function: str, atmosphere: Any, kw: Mapping[str, Any]) -> Any:
    check_keywords(function, kw, _ATMOSPHERE_FIELDS, ("atmosphere",))
    return as_atmosphere(atmosphere, **kw).to_c()


def scattering_coefficients(wavelength_nm: ArrayLike, atmosphere: Any = None,
                            **kw: Any) -> Tuple[Any, Any]:
    """(β_R, β_M) in m⁻¹ at wavelength_nm (scalar, or an array → two arrays)."""
    c = _c_atmosphere("scattering_coefficients", atmosphere, kw)
    wl = np.asarray(wavelength_nm, dtype=np.float64)
    br = np.empty(wl.shape)
    bm = np.empty(wl.shape)
    r, m = ctypes.c_double(), ctypes.c_double()
    for idx, w in np.ndenumerate(wl):
        N.call("aerial_atmosphere_scattering_coefficients", ctypes.byref(c), float(w), ctypes.byref(r),
               ctypes.byref(m))
        br[idx], bm[idx] = r.value, m.value
    if wl.ndim == 0:
        return float(br), float(bm)
    return br, bm


def visibility(atmosphere: Any = None, **kw: Any) -> float:
    """Meteorological visibility V = 3.912 / β_sc(550 nm), metres."""
    c = _c_atmosphere("visibility", atmosphere, kw)
    v = ctypes.c_double()
    N.call("aerial_visibility_from_turbidity", ctypes.byref(c), ctypes.byref(v))
    return v.value


def turbidity_from_visibility(visibility_m: float, atmosphere: Any = None, **kw: Any) -> float:
    """The T whose visibility (at the atmosphere's height and model) is visibility_m."""
    c = _c_atmosphere("turbidity_from_visibility", atmosphere, kw)
    t = ctypes.c_double()
    N.call("aerial_turbidity_from_visibility", ctypes.byref(c), float(visibility_m),
           ctypes.byref(t))
    return t.value


def weather_class(atmosphere: Any = None, **kw: Any) -> Tuple[int, Optional[str]]:
    """(class index, name) — McCartney's class from β_M(550 nm)."""
    c = _c_atmosphere("weather_class", atmosphere, kw)
    k = ctypes.c_int32()
    N.call("aerial_atmosphere_weather_class", ctypes.byref(c), ctypes.byref(k))
    return k.value, weather_class_name(k.value)


def weather_class_name(weather_class_index: int) -> Optional[str]:
    return N.decode(N.call_value("aerial_weather_class_name", int(weather_class_index)))


__all__ = ["Atmosphere", "as_atmosphere", "model_from_name", "model_name",
           "scattering_coefficients", "visibility", "turbidity_from_visibility", "weather_class",
           "weather_class_name"]
