# Which `aerial` the suite tests:
#   - an installed package (pip install ./bindings/python, or its wheel), when the interpreter has one
#     outside this source tree: the suite then tests what users get, library included
#     (aerial/_lib/libaerial.so.1), with no environment variables;
#   - otherwise the in-tree package (bindings/python/aerial), with the library from AERIAL_LIBRARY or
#     the repository's build*/ (bindings/run_tests.sh sets AERIAL_LIBRARY=build).
# AERIAL_TEST_INTREE=1 forces the in-tree package. The header line of the pytest run names both.
import importlib.util
import os
import sys

_INTREE = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))


def _installed_elsewhere():
    if os.environ.get("AERIAL_TEST_INTREE") == "1":
        return False
    try:
        spec = importlib.util.find_spec("aerial")
    except (ImportError, ValueError):
        return False
    origin = os.path.abspath(spec.origin) if spec is not None and spec.origin else None
    return origin is not None and not origin.startswith(_INTREE + os.sep)


if not _installed_elsewhere():
    sys.path.insert(0, _INTREE)


def pytest_report_header(config):
    import aerial
    from aerial import _native

    try:
        lib = _native.library_path()
    except Exception as e:  # reported by the tests themselves
        lib = "not found (%s)" % type(e).__name__
    return "aerial package: %s; libaerial: %s" % (os.path.dirname(aerial.__file__), lib)


def pytest_configure(config):
    config.addinivalue_line("markers", "aerial_requires(*symbols): the libaerial exports the test "
                            "needs; a missing one fails the test (support.requires)")


def pytest_runtest_setup(item):
    """A test marked with support.requires(...) fails, naming them, when libaerial lacks one of
    the exports it needs (a dropped export must not pass CI as a skip)."""
    import pytest
    from support import missing_exports

    symbols = [s for mark in item.iter_markers("aerial_requires") for s in mark.args]
    missing = missing_exports(symbols)
    if missing:
        pytest.fail("libaerial does not export: " + ", ".join(sorted(set(missing))),
                    pytrace=False)


# ---- skips, listed and judged (.ci/skips.py, .ci/skip-allowlist.txt) ------------------------------
# Every skipped test (and every skipped module) is listed at the end of the run with its reason.
# With CI=true (or AERIAL_STRICT_SKIPS=1) a skip that the allow-list has no entry for fails the
# run. Test ids in the allow-list: pytest:<file>::<test> for the in-tree package's run
# (bindings/run_tests.sh), pytest-wheel:<file>::<test> for an installed package's (.ci/wheel.sh).
_RUNNER = "pytest-wheel" if _installed_elsewhere() else "pytest"
_SKIPS = []
_SKIP_REPORT = []
_CI_DIR = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "..", ".ci"))


def _skip_id(nodeid):
    path, _, rest = nodeid.partition("::")
    return os.path.basename(path) + ("::" + rest if rest else "")


def _skip_reason(report):
    longrepr = report.longrepr
    if isinstance(longrepr, tuple) and len(longrepr) == 3:
        return str(longrepr[2]).replace("Skipped: ", "", 1)
    return str(longrepr)


def pytest_runtest_logreport(report):
    if report.skipped and not hasattr(report, "wasxfail"):
        _SKIPS.append((_RUNNER, _skip_id(report.nodeid), _skip_reason(report)))


def pytest_collectreport(report):
    if report.skipped:
        _SKIPS.append((_RUNNER, _skip_id(report.nodeid), _skip_reason(report)))


def pytest_sessionfinish(session, exitstatus):
    import importlib.util
    import io

    spec = importlib.util.spec_from_file_location("aerial_ci_skips",
                                                  os.path.join(_CI_DIR, "skips.py"))
    skips = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(skips)
    out = io.StringIO()
    out.write("skips: %s, %d skipped\n" % (_RUNNER, len(_SKIPS)))
    bad = skips.judge(_SKIPS, out=out)
    _SKIP_REPORT.append(out.getvalue())
    if bad and skips.strict() and session.exitstatus == 0:
        session.exitstatus = 1


def pytest_terminal_summary(terminalreporter):
    for text in _SKIP_REPORT:
        for line in text.splitlines():
            terminalreporter.write_line(line)
