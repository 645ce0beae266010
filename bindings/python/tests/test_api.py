"""The public surface: __all__ and star imports, PEP 484 hints on every public
function and class, the py.typed marker in the package and the wheel, keyword errors in the
caller's terms."""

import inspect
import pathlib
import typing

import numpy as np
import pytest

import aerial

PACKAGE = pathlib.Path(aerial.__file__).parent


def test_all_names_exist_and_star_import_gives_exactly_them():
    assert len(aerial.__all__) == len(set(aerial.__all__))
    missing = [n for n in aerial.__all__ if not hasattr(aerial, n)]
    assert not missing
    ns = {}
    exec("from aerial import *", ns)
    ns.pop("__builtins__", None)
    assert set(ns) == set(aerial.__all__)
    for name in ("apply", "remove", "transfer", "estimate_turbidity", "attenuation", "lut",
                 "sky_render", "srgb_to_linear", "linear_to_srgb", "Context", "Tracker",
                 "AerialError", "EXPECTED_ABI_VERSION"):
        assert name in aerial.__all__
    # no submodule, private name or built-in shadow (aerial.IOError stays an attribute)
    assert not [n for n in aerial.__all__ if n.startswith("_") or inspect.ismodule(getattr(aerial, n))]
    assert "IOError" not in aerial.__all__ and aerial.IOError is aerial.AerialIOError


def _public_callables():
    for name in aerial.__all__:
        obj = getattr(aerial, name)
        if inspect.isclass(obj):
            if not obj.__module__.startswith("aerial"):
                continue
            yield name, obj
            for mname, m in vars(obj).items():
                if mname.startswith("_") and mname != "__init__":
                    continue
                f = m.__func__ if isinstance(m, (classmethod, staticmethod)) else m
                if isinstance(f, property):
                    f = f.fget
                if inspect.isfunction(f):
                    yield "%s.%s" % (name, mname), f
        elif inspect.isfunction(obj):
            yield name, obj


def test_every_public_function_and_method_is_annotated():
    unannotated = []
    for name, f in _public_callables():
        if inspect.isclass(f):
            continue
        sig = inspect.signature(f)
        params = [p for p in sig.parameters.values() if p.name not in ("self", "cls")]
        bare = [p.name for p in params if p.annotation is inspect.Parameter.empty]
        if bare or sig.return_annotation is inspect.Signature.empty:
            unannotated.append((name, bare))
    assert not unannotated, unannotated
    # and every hint resolves at run time (no dangling forward reference)
    unresolved = []
    for name, f in _public_callables():
        if not inspect.isclass(f):
            try:
                typing.get_type_hints(f)
            except Exception as e:  # noqa: BLE001 — report every failure
                unresolved.append((name, repr(e)))
    assert not unresolved, unresolved


def test_py_typed_marker_ships():
    assert (PACKAGE / "py.typed").is_file()
    pathutil = pytest.importorskip("scikit_build_core.build._pathutil")
    source = pathlib.Path(__file__).resolve().parent.parent / "aerial"
    if not (source / "py.typed").is_file():
        pytest.skip("not run from the source tree")
    files = {str(t) for _, t in pathutil.iter_package_files(
        packages={"aerial": str(source)}, include=[], src_exclude=[], target_exclude=[],
        build_dir="../../build/wheel", mode="default")}
    assert "aerial/py.typed" in files and "aerial/srgb.py" in files


# ---- keyword errors in the caller's terms ------------------------------------------------------
SKY = np.full((32, 32, 3), 0.5, dtype=np.float32)
IMG = np.full((4, 4, 3), 0.5, dtype=np.float32)
DEPTH = np.full((4, 4), 1000.0, dtype=np.float32)


@pytest.mark.parametrize("call, function, keyword, suggestion", [
    (lambda: aerial.estimate_turbidity(SKY, (0.5, 1.0), robust_modee="off"),
     "estimate_turbidity", "robust_modee", "robust_mode"),
    (lambda: aerial.estimate_turbidity_samples([[0.5, 0.0]], [1.0], (0.5, 1.0), seedd=3),
     "estimate_turbidity_samples", "seedd", "seed"),
    (lambda: aerial.estimate_turbidity(SKY, (0.5, 1.0), sky_mak=None),
     "estimate_turbidity", "sky_mak", "sky_mask"),
    (lambda: aerial.apply(IMG, DEPTH, turbidty=3.0), "apply", "turbidty", "turbidity"),
    (lambda: aerial.remove(IMG, DEPTH, remove_gamma_flor=0.1), "remove", "remove_gamma_flor",
     "remove_gamma_floor"),
    (lambda: aerial.attenuation([1000.0], observer_height=10.0), "attenuation", "observer_height",
     "observer_height_m"),
    (lambda: aerial.attenuation_reference([1000.0], turbidityy=2.0), "attenuation_reference",
     "turbidityy", "turbidity"),
    (lambda: aerial.lut(widht=16), "lut", "widht", "width"),
    (lambda: aerial.lut_size_bytes(max_distance=1e4), "lut_size_bytes", "max_distance",
     "max_distance_m"),
    (lambda: aerial.estimate_options(sample_cont=10), "estimate_options", "sample_cont",
     "sample_count"),
    (lambda: aerial.tracker_options(lut_tolerence=0.1), "tracker_options", "lut_tolerence",
     "lut_tolerance"),
    (lambda: aerial.Tracker(probe_cont=4), "Tracker", "probe_cont", "probe_count"),
    (lambda: aerial.visibility(turbidty=3.0), "visibility", "turbidty", "turbidity"),
    (lambda: aerial.scattering_coefficients(550.0, modle="zhao"), "scattering_coefficients",
     "modle", "model"),
    (lambda: aerial.Atmosphere().replace(turbidty=2.0), "Atmosphere.replace", "turbidty",
     "turbidity"),
    (lambda: aerial.apply(IMG, DEPTH, {"turbidty": 3.0}), "Atmosphere", "turbidty", "turbidity"),
    (lambda: aerial.sky_render(8, 8, turbidty=3.0), "sky_render", "turbidty", None),
    (lambda: aerial.transfer(IMG, DEPTH, 2.0, 3.0, exakt=1), "transfer", "exakt", None),
])
def test_misspelt_keyword_names_the_public_function(call, function, keyword, suggestion):
    with pytest.raises(TypeError) as info:
        call()
    msg = str(info.value)
    assert function + "()" in msg and repr(keyword) in msg, msg
    if suggestion is not None:
        assert "did you mean" in msg and repr(suggestion) in msg, msg
    for internal in ("estimate_options()", "as_atmosphere", "_estimate_options", "_as_desc",
                     "tracker_options()", "_c_atmosphere"):
        if not function.startswith(internal.rstrip("()")):
            assert internal not in msg, msg


def test_tracker_update_keyword_error():
    with aerial.Tracker() as t:
        with pytest.raises(TypeError, match=r"Tracker\.update\(\).*'sampel_count'.*'sample_count'"):
            t.update(SKY, (0.5, 1.0), 0.0, sampel_count=10)


def test_context_method_keyword_errors():
    with aerial.Context() as ctx:
        with pytest.raises(TypeError, match=r"Context\.attenuation\(\).*'turbidty'"):
            ctx.attenuation([100.0], turbidty=2.0)
        with pytest.raises(TypeError, match=r"Context\.lut\(\).*'widht'.*'width'"):
            ctx.lut(widht=16)


def test_unknown_keyword_without_close_match_lists_the_accepted_ones():
    with pytest.raises(TypeError, match=r"estimate_turbidity\(\).*'zzz'.*accepted keywords:.*"
                                        r"sample_count"):
        aerial.estimate_turbidity(SKY, (0.5, 1.0), zzz=1)
