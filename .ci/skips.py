#!/usr/bin/env python3
"""Skipped tests, listed and judged against .ci/skip-allowlist.txt.

Every runner's skips go through here: ctest's and pytest's JUnit XML, NUnit's TestResult.xml, and
the scripts' own skip paths (`record`). Each skip is printed with its reason and, when the
allow-list has an entry for it, the entry's reason. With CI=true (or AERIAL_STRICT_SKIPS=1) a skip
that no entry matches makes the command exit 1; elsewhere the skips are only listed.

  skips.py junit RUNNER FILE      ctest --output-junit / pytest --junitxml output
  skips.py nunit FILE             NUnit 2.x TestResult.xml (ignored and not-run tests)
  skips.py record RUNNER ID REASON...   a skip the caller saw itself (a script's skip path)
  skips.py summary                every skip recorded in the ledger, one line each

Every command above except summary appends its skips to the ledger, $AERIAL_SKIP_LEDGER when set
(tab-separated: runner, id, reason, allow-list reason or "-"), so .ci/test.sh can list them all at
the end. Standard library only; importable (the pytest conftest uses judge()).
"""
import fnmatch
import os
import re
import sys
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
ALLOWLIST = os.environ.get("AERIAL_SKIP_ALLOWLIST", os.path.join(HERE, "skip-allowlist.txt"))


def strict():
    return os.environ.get("CI", "").lower() == "true" or os.environ.get("AERIAL_STRICT_SKIPS") == "1"


def load_allowlist(path=ALLOWLIST):
    """[(runner glob, id glob, reason)] from lines `RUNNER:ID-GLOB | REASON` (# comments)."""
    entries = []
    with open(path, encoding="utf-8") as f:
        for n, raw in enumerate(f, 1):
            line = raw.strip()
            if not line or line.startswith("#"):
                continue
            m = re.match(r"^([^:|\s]+):(\S+)\s*\|\s*(\S.*)$", line)
            if not m:
                sys.exit("%s:%d: expected `RUNNER:ID-GLOB | REASON`, got: %s" % (path, n, line))
            entries.append((m.group(1), m.group(2), m.group(3).strip()))
    return entries


def allowed(runner, test_id, entries):
    for r, pattern, reason in entries:
        if fnmatch.fnmatchcase(runner, r) and fnmatch.fnmatchcase(test_id, pattern):
            return reason
    return None


def one_line(text, limit=300):
    text = " ".join((text or "").split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def judge(skips, out=sys.stdout):
    """skips: [(runner, id, reason)]. Prints each, appends to the ledger; returns the number that
    no allow-list entry matches."""
    entries = load_allowlist()
    bad = 0
    ledger = os.environ.get("AERIAL_SKIP_LEDGER")
    rows = []
    for runner, test_id, reason in skips:
        listed = allowed(runner, test_id, entries)
        reason = one_line(reason) or "(no reason given)"
        if listed is None:
            bad += 1
            print("skip NOT ALLOWED  %s:%s — %s" % (runner, test_id, reason), file=out)
        else:
            print("skip allowed      %s:%s — %s [allow-list: %s]" % (runner, test_id, reason, listed),
                  file=out)
        rows.append("\t".join([runner, test_id, reason, listed or "-"]))
    if ledger and rows:
        with open(ledger, "a", encoding="utf-8") as f:
            f.write("\n".join(rows) + "\n")
    if bad:
        verdict = "fails the run (CI)" if strict() else "would fail in CI"
        print("skips: %d skip(s) not on %s: %s; add an entry with its reason there if the skip is "
              "right" % (bad, os.path.relpath(ALLOWLIST), verdict), file=out)
    return bad


def gtest_reason(output):
    """The message GTEST_SKIP() printed: the lines between `...: Skipped` and `[  SKIPPED ]`."""
    m = re.search(r"^[^\n]*: Skipped\n(.*?)\n\[  SKIPPED \]", output or "", re.S | re.M)
    return m.group(1) if m else None


def junit_skips(runner, path):
    root = ET.parse(path).getroot()
    skips = []
    for case in root.iter("testcase"):
        skipped = case.find("skipped")
        status = case.get("status", "")
        if skipped is None and status not in ("notrun", "disabled"):
            continue
        name = case.get("name", "")
        cls = case.get("classname", "")
        if runner == "ctest":  # a parameterised GoogleTest case: "Suite/Test.Name/p  # GetParam() = ..."
            test_id = re.sub(r"\s+# GetParam\(\) = .*$", "", name)
        else:
            test_id = "%s::%s" % (cls, name) if cls else name
        output = "".join(e.text or "" for e in case.findall("system-out"))
        reason = None
        if skipped is not None:
            reason = skipped.get("message") or skipped.text
            if runner == "ctest":  # ctest's message is only "SKIP_REGULAR_EXPRESSION matched"
                reason = gtest_reason(output) or last_lines(output) or reason
        skips.append((runner, test_id, reason or ("ctest status " + status)))
    return skips


def last_lines(text, n=2):
    lines = [l for l in (text or "").splitlines() if l.strip()]
    return " / ".join(lines[-n:])


def nunit_skips(path):
    root = ET.parse(path).getroot()
    skips = []
    for case in root.iter("test-case"):
        executed = case.get("executed", "True")
        result = case.get("result", "")
        if executed == "True" and result not in ("Ignored", "Skipped", "NotRunnable", "Inconclusive"):
            continue
        msg = case.find("./reason/message")
        reason = msg.text if msg is not None and msg.text else result
        skips.append(("nunit", case.get("name", "?"), "%s: %s" % (result or "not run", reason)))
    return skips


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    cmd = argv[1]
    if cmd == "junit" and len(argv) == 4:
        skips = junit_skips(argv[2], argv[3])
        print("skips: %s, %d skipped (%s)" % (argv[2], len(skips), argv[3]))
    elif cmd == "nunit" and len(argv) == 3:
        skips = nunit_skips(argv[2])
        print("skips: NUnit, %d ignored or not run (%s)" % (len(skips), argv[2]))
    elif cmd == "record" and len(argv) >= 5:
        skips = [(argv[2], argv[3], " ".join(argv[4:]))]
    elif cmd == "summary":
        ledger = os.environ.get("AERIAL_SKIP_LEDGER")
        rows = []
        if ledger and os.path.exists(ledger):
            with open(ledger, encoding="utf-8") as f:
                rows = [l.rstrip("\n").split("\t") for l in f if l.strip()]
        print("skips: %d in all" % len(rows))
        for runner, test_id, reason, listed in rows:
            print("  %s:%s — %s [%s]" % (runner, test_id, reason,
                                         "allow-list: " + listed if listed != "-" else "NOT ALLOWED"))
        return 1 if strict() and any(r[3] == "-" for r in rows) else 0
    else:
        sys.exit(__doc__)
    return 1 if judge(skips) and strict() else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
