#!/usr/bin/env python3
"""The product speaks of itself, not of how it was made: no tracked file (code, comments, tests,
docs, CHANGELOG) tells the history of its own making (the words PATTERNS lists).
History belongs in commit messages.

Files: `git ls-files` in the repository root, or, outside a git checkout, every file under it except
.git/ and build*/ folders. Files that are not UTF-8 text (images, EXR, fuzz seeds) are skipped.
Each hit of PATTERNS (case-insensitive) fails unless a line of the allow-list matches it:

    PATH-GLOB <TAB> REGEX <TAB> REASON

PATH-GLOB is an fnmatch pattern on the path relative to the root, REGEX (case-insensitive) must
match the hit's line, REASON says why the word is a fact there. Blank lines and lines starting with
'#' are ignored; an allow-list line with an empty reason, or one that matches nothing, fails too.
The allow-list itself is not scanned.

    narrative_test.py [--root DIR] [--allowlist FILE]
"""
import argparse
import fnmatch
import os
import re
import subprocess
import sys

PATTERNS = [
    re.compile(r"\bissues? #?[0-9]+\b(?!\s+per\s+(cycle|clock))", re.I),  # not "vaddps issues 2 per cycle"
    re.compile(r"\bsessions?\b", re.I),
    re.compile(r"\bdeliverables?\b", re.I),
    re.compile(r"\bmust[- ]shows?\b", re.I),
    re.compile(r"\bthis month\b", re.I),
    re.compile(r"\bstop [0-9]", re.I),
]


def tracked_files(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z"], check=True,
                             stdout=subprocess.PIPE, stderr=subprocess.DEVNULL).stdout
        files = [f for f in out.decode("utf-8", "surrogateescape").split("\0") if f]
        if files:
            return files
    except (OSError, subprocess.CalledProcessError):
        pass
    files = []
    for d, dirs, names in os.walk(root):
        dirs[:] = [x for x in dirs if x != ".git" and not x.startswith("build")]
        files += [os.path.relpath(os.path.join(d, n), root) for n in names]
    return sorted(files)


def read_allowlist(path):
    rules, errors = [], []
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            parts = line.split("\t")
            if len(parts) != 3 or not parts[2].strip():
                errors.append("%s:%d: want PATH-GLOB<TAB>REGEX<TAB>REASON: %r" % (path, n, line))
                continue
            rules.append({"where": "%s:%d" % (os.path.basename(path), n), "glob": parts[0].strip(),
                          "regex": re.compile(parts[1], re.I), "used": 0})
    return rules, errors


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default=os.path.normpath(os.path.join(here, "..", "..")))
    ap.add_argument("--allowlist", default=os.path.join(here, "narrative_allowlist.txt"))
    args = ap.parse_args()
    rules, errors = read_allowlist(args.allowlist)
    hits = checked = 0
    for rel in tracked_files(args.root):
        path = os.path.join(args.root, rel)
        if os.path.abspath(path) == os.path.abspath(args.allowlist) or not os.path.isfile(path):
            continue
        try:
            with open(path, encoding="utf-8") as f:
                lines = f.read().splitlines()
        except (UnicodeDecodeError, OSError):
            continue
        checked += 1
        for n, line in enumerate(lines, 1):
            if not any(p.search(line) for p in PATTERNS):
                continue
            hits += 1
            rule = next((r for r in rules if fnmatch.fnmatch(rel, r["glob"]) and r["regex"].search(line)),
                        None)
            if rule:
                rule["used"] += 1
            else:
                errors.append("%s:%d: %s" % (rel, n, line.strip()[:160]))
    errors += ["%s: allow-list line matches nothing (remove it)" % r["where"] for r in rules if not r["used"]]
    print("narrative: %d text files checked, %d hits, %d allowed" % (checked, hits, sum(r["used"] for r in rules)))
    if errors:
        print("FAILED: %d line(s) tell the product's history instead of its facts (state the fact, or "
              "add a reasoned line to %s):" % (len(errors), os.path.relpath(args.allowlist, args.root)))
        for e in errors:
            print("  " + e)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
