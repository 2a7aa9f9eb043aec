#!/usr/bin/env bash
# Install the ARM cross toolchain through apt when it is missing (fresh machines, CI).
set -euo pipefail
if command -v arm-none-eabi-gcc >/dev/null 2>&1 && command -v arm-none-eabi-nm >/dev/null 2>&1 \
   && echo '#include <math.h>' | arm-none-eabi-gcc -x c -fsyntax-only - >/dev/null 2>&1; then
  exit 0
fi
echo "geoslew: installing the ARM cross toolchain (gcc-arm-none-eabi, newlib) through apt" >&2
SUDO=""
if [ "$(id -u)" != "0" ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi >/dev/null
arm-none-eabi-gcc --version | head -1
