#!/usr/bin/env bash
# Install cppcheck (with its MISRA C 2012 addon, misra.py) through apt when it is missing
# (fresh machines, CI): used by `make lint` (tools/lint.py).
set -euo pipefail
if command -v cppcheck >/dev/null 2>&1 && [ -n "$(tools/find_misra_addon.sh 2>/dev/null || true)" ]; then
  exit 0
fi
echo "geoslew: installing cppcheck (and its MISRA addon) through apt" >&2
SUDO=""
if [ "$(id -u)" != "0" ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq cppcheck >/dev/null
cppcheck --version
