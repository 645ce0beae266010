# Sourced by the .ci scripts: apt_ensure WHO PACKAGE... installs the Debian packages that dpkg does
# not list as installed (none: returns at once, no apt-get run). apt-get update runs once per
# process, before the first install; sudo is used only when not root. One progress line per step
# on stderr, prefixed with WHO.
_aerial_apt_updated=0
apt_ensure() {
  local who="$1"; shift
  local missing=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -gt 0 ] || return 0
  local sudo=()
  [ "$(id -u)" = "0" ] || sudo=(sudo)
  if [ $_aerial_apt_updated -eq 0 ]; then
    echo "$who: apt-get update" >&2
    "${sudo[@]}" apt-get update -qq >&2
    _aerial_apt_updated=1
  fi
  echo "$who: apt-get install ${missing[*]}" >&2
  # env after sudo: sudo's env_reset would drop a DEBIAN_FRONTEND set in front of it
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
}
