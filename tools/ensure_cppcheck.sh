#!/usr/bin/env bash
# Install cppcheck (with its MISRA C:2012 addon, addons/misra.py) through apt when it is
# missing (fresh machines, CI): used by `make lint` (tools/lint.py).
set -euo pipefail
have_misra() {
  command -v cppcheck >/dev/null 2>&1 || return 1
  for d in /usr/lib/x86_64-linux-gnu/cppcheck /usr/lib/aarch64-linux-gnu/cppcheck /usr/lib/cppcheck \
           /usr/share/cppcheck /usr/local/share/cppcheck /usr/local/lib/cppcheck; do
    [ -f "$d/addons/misra.py" ] && return 0
  done
  return 1
}
if have_misra; then exit 0; fi
echo "geoslew: installing cppcheck (and its MISRA addon) through apt" >&2
SUDO=""
if [ "$(id -u)" != "0" ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq cppcheck >/dev/null
cppcheck --version
