#!/usr/bin/env bash
# Creates, or reuses, the virtual environment the Python tests run in and prints the path of its
# interpreter on stdout (progress lines go to stderr). pip installs into the venv only, so this
# works where the system Python is externally managed (PEP 668, Debian bookworm).
#   AERIAL_VENV         the venv's folder (default: build/venv in the repository)
#   AERIAL_VENV_PYTHON  the interpreter that creates it (default: python3 on PATH — pyenv's or
#                       /usr/bin/python3)
# A venv that already has every package is reused as is (no pip run). A Debian python3 without
# ensurepip gets the python3-venv package (apt-get, sudo when not root). Nothing is pinned.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/.." && pwd)"
source "$here/apt.sh"

PACKAGES=(numpy scipy pytest pvlib hypothesis matplotlib)   # pip name = import name for all
venv="${AERIAL_VENV:-$repo/build/venv}"
case "$venv" in /*) ;; *) venv="$PWD/$venv" ;; esac
base="${AERIAL_VENV_PYTHON:-python3}"
py="$venv/bin/python"
stamp="$venv/.aerial-packages"
say() { echo "venv: $*" >&2; }

missing_modules() {  # the PACKAGES the venv cannot import, one per line (all when it is broken)
  "$py" - "${PACKAGES[@]}" 2>/dev/null <<'PY' || printf '%s\n' "${PACKAGES[@]}"
import importlib.util, sys
for name in sys.argv[1:]:
    if importlib.util.find_spec(name) is None:
        print(name)
PY
}

# Reused when it runs, finds every package and was completed by this script (the stamp is
# written only after a pip install that succeeded, so an interrupted one is redone).
if [ -x "$py" ] && "$py" -c "" 2>/dev/null; then
  if [ "$(cat "$stamp" 2>/dev/null)" = "${PACKAGES[*]}" ] && [ -z "$(missing_modules)" ]; then
    echo "$py"; exit 0
  fi
else
  if [ -e "$venv" ]; then
    # a venv whose interpreter is gone (its base Python was removed or moved): make it again
    [ -f "$venv/pyvenv.cfg" ] || { say "$venv exists and is not a venv: set AERIAL_VENV"; exit 1; }
    say "$venv does not run; recreating it"
    rm -rf "$venv"
  fi
  if ! command -v "$base" >/dev/null 2>&1; then
    [ "$base" = python3 ] || { say "$base not found"; exit 1; }
    apt_ensure venv python3 python3-venv
  fi
  if ! "$base" -c "import venv, ensurepip" 2>/dev/null; then
    apt_ensure venv python3-venv   # Debian's python3 has ensurepip in python3.X-venv
  fi
  say "creating $venv (from $("$base" -c 'import sys; print(sys.executable, sys.version.split()[0])'))"
  mkdir -p "$(dirname "$venv")"
  "$base" -m venv "$venv" >&2
fi

"$py" -m pip --version >/dev/null 2>&1 || "$py" -m ensurepip -q >&2   # a venv made half-way
say "pip install ${PACKAGES[*]} (into $venv)"
"$py" -m pip install -q --disable-pip-version-check --no-input "${PACKAGES[@]}" >&2
still="$(missing_modules)"
[ -z "$still" ] || { say "still missing after pip install: $(echo $still)"; exit 1; }
echo "${PACKAGES[*]}" >"$stamp"
echo "$py"
