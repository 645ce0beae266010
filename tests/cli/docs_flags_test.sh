#!/usr/bin/env bash
# Docs that cannot drift:
#  1. for every subcommand that `aerial help` lists, the flags of its `--help` flag table (the
#     "flags:" block, generated from the command's one flag table, which also drives its parsing)
#     and the flags of its bullet in docs/cli.md ("Subcommands ...") are the same set, and every
#     flag its synopsis (the "usage:" block) names is in that table;
#  2. every flag docs/cli.md or the table lists for a subcommand is accepted by it (no "unknown
#     flag");
#  3. every design document a comment or doc cites (DESIGN.md, SPEC.md, CLI.md, STYLE.md, docs/…,
#     shared/…) exists in the repository, and every "SPEC §N" / "docs/equations.md §N" names a
#     section of docs/equations.md.
# $1 = path of the aerial binary.
set -u
A="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"  # absolute: the accepted-flag runs cd away
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
DOCS="$ROOT/docs/cli.md"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

# flags TEXT-FILE: the distinct flags (-o, --name) in a file, one a line
flags() { grep -oE '(^|[^A-Za-z0-9_-])(-o|--[a-z][a-z0-9-]*)' "$1" | sed -E 's/^[^-]*//' | sort -u; }

commands=$("$A" help | awk '/^  [a-z]/ {print $1}')
[ -n "$commands" ] || fail "'aerial help' lists no subcommands"
for cmd in $commands; do
  "$A" "$cmd" --help > "$T/help" 2>&1 || fail "$cmd --help: exit $?"
  # the synopsis: the "usage:" line and the indented lines that continue it
  awk '/^usage:/ {u = 1; print; next} u && /^[ \t]/ {print; next} {u = 0}' "$T/help" > "$T/usage"
  [ -s "$T/usage" ] || { fail "$cmd --help has no usage: line"; continue; }
  # the flag table: "flags:" and the lines "  -NAME [VALUE]  help" that follow it
  awk '/^flags:/ {f = 1; next} f && /^  -/ {print $1; next} {f = 0}' "$T/help" |
    grep -vx -- --help | sort -u > "$T/help_flags"
  [ -s "$T/help_flags" ] || fail "$cmd --help has no flags: table"
  flags "$T/usage" | grep -vx -- --help > "$T/usage_flags"
  for f in $(comm -23 "$T/usage_flags" "$T/help_flags"); do
    fail "aerial $cmd --help: its usage line names $f, its flag table does not"
  done
  # docs/cli.md: the bullet "- `CMD ..." of the subcommand list, up to the next bullet or paragraph
  awk -v cmd="$cmd" '
    /^Subcommands/ {section = 1; next}
    section && seen && /^[^ -]/ {section = 0}
    section && /^- `/ {seen = 1; inside = (index($0, "- `" cmd " ") == 1 || index($0, "- `" cmd "`") == 1)}
    section && inside {print}' "$DOCS" > "$T/bullet"
  [ -s "$T/bullet" ] || { fail "docs/cli.md has no bullet for '$cmd'"; continue; }
  flags "$T/bullet" | grep -vx -- --help > "$T/doc_flags"
  for f in $(comm -23 "$T/help_flags" "$T/doc_flags"); do
    fail "aerial $cmd --help prints $f, docs/cli.md's '$cmd' entry does not"
  done
  for f in $(comm -13 "$T/help_flags" "$T/doc_flags"); do
    fail "docs/cli.md's '$cmd' entry lists $f, aerial $cmd --help does not"
  done
  # accepted: the flag parser does not call it unknown (run in a scratch folder: `demo -o` writes)
  mkdir -p "$T/run" && rm -rf "$T/run"/*
  for f in $(sort -u "$T/doc_flags" "$T/help_flags"); do
    [ "$cmd" = demo ] && [ "$f" = -o ] && continue  # would run the whole demo
    (cd "$T/run" && timeout 20 "$A" "$cmd" "$f" < /dev/null > /dev/null 2> "$T/err")
    rc=$?
    grep -q "unknown flag" "$T/err" &&
      fail "aerial $cmd rejects $f, which docs/cli.md or --help lists: $(cat "$T/err")"
    [ $rc -ge 124 ] &&
      fail "aerial $cmd $f: exit $rc (a crash, an internal error or a hang): $(cat "$T/err")"
  done
  echo "ok: $cmd: $(wc -l < "$T/help_flags") flags in --help and docs/cli.md"
done

# --- references resolve inside the repository --------------------------------------------------
cd "$ROOT"
scan_dirs="core capi samples bindings tests bench docs README.md CHANGELOG.md CMakeLists.txt cmake .ci"
# only text sources; generated/vendored data and this script's own patterns are not scanned
grep -rnoIE --exclude-dir=data --exclude='*.meta' --exclude=docs_flags_test.sh \
  '(\.\./)?(shared/[A-Za-z0-9_./-]*|docs/[A-Za-z0-9_-]+\.md|\b(DESIGN|SPEC|CLI|STYLE)\.md)' \
  $scan_dirs 2> /dev/null > "$T/refs"
while IFS= read -r line; do
  where="${line%:*}" ref="${line##*:}"
  case "$ref" in
    # The real camera frames are read in place beside the checkout (their licences keep them out
    # of the repository); the tests and benchmarks that read them say so when they are absent.
    *shared/data/cam*) ;;
    *shared/*) fail "$where cites '$ref', outside the repository (ship it under docs/ or tests/data/)" ;;
    docs/*) [ -f "$ref" ] || fail "$where cites '$ref', which does not exist" ;;
    *) base="${ref##*/}"
       [ -f "docs/$base" ] || [ -f "$base" ] || fail "$where cites '$ref', which is not in the repository (docs/…)" ;;
  esac
done < "$T/refs"
# "SPEC §N" (the old name) must not come back; "equations.md §N" must name a section that exists
grep -rnIE --exclude-dir=data --exclude='*.meta' --exclude=docs_flags_test.sh 'SPEC[  ]?§' $scan_dirs \
  2> /dev/null | head -5 | while IFS= read -r l; do echo "FAIL: cites SPEC §…: $l" >&2; echo x; done > "$T/spec"
[ -s "$T/spec" ] && failures=$((failures + $(wc -l < "$T/spec")))
for sec in $(grep -rhoIE --exclude-dir=data --exclude=docs_flags_test.sh 'equations\.md §[0-9]+' $scan_dirs \
               2> /dev/null | grep -oE '[0-9]+$' | sort -u); do
  grep -qE "^## §$sec[ .]" docs/equations.md || fail "docs/equations.md has no section §$sec (cited)"
done

[ "$failures" = 0 ] || { echo "$failures failure(s)" >&2; exit 1; }
echo "docs_flags_test: all passed"
