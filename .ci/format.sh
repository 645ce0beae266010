#!/usr/bin/env bash
# Formatting check: every C and C++ file of the formatted folders must be as clang-format
# (the repository's .clang-format: Google style, 100 columns) writes it. Exits non-zero, listing
# each file and line, when one is not. Fix with: bash .ci/format.sh --fix
# The public headers (capi/include/aerial/*.h) are laid out by hand and say so with
# "clang-format off"; clang-format honours that.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
fmt="$(command -v clang-format-14 || command -v clang-format || true)"
[ -n "$fmt" ] || { echo "format: clang-format-14 not found (bash .ci/setup.sh installs it)"; exit 2; }
mapfile -t files < <(git ls-files 'core/*.cpp' 'core/*.hpp' 'core/*.h' 'core/*.inc' \
  'capi/*.cpp' 'capi/*.hpp' 'capi/*.h' 'tests/*.cpp' 'tests/*.hpp' 'tests/*.c' 'tests/*.h' \
  'bench/*.cpp' 'bench/*.hpp' 'samples/*.c' 'samples/*.h' 'tools/*.cpp' 'tools/*.hpp' 'tools/*.h')
if [ "${1:-}" = "--fix" ]; then
  "$fmt" -i "${files[@]}"
  echo "format: rewrote ${#files[@]} files in place"
  exit 0
fi
"$fmt" --dry-run -Werror "${files[@]}"
echo "format: ${#files[@]} files as clang-format writes them ($("$fmt" --version | head -1))"
