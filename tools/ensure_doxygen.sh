#!/usr/bin/env bash
# Install Doxygen through apt when it is missing (`make docs` on fresh machines, CI).
set -euo pipefail
if command -v doxygen >/dev/null 2>&1; then
  exit 0
fi
echo "geoslew: installing doxygen through apt" >&2
SUDO=""
if [ "$(id -u)" != "0" ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq doxygen >/dev/null
doxygen --version
