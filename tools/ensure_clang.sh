#!/usr/bin/env bash
# Install clang with libFuzzer and the sanitizer runtimes through apt when missing (fresh
# machines, CI), as tools/ensure_toolchain.sh does for the ARM toolchain. Debian/Ubuntu:
# `clang` (the default clang-N) and `libclang-rt-dev` (its compiler-rt: libFuzzer, ASan,
# UBSan; only Recommended by clang, so named here).
set -euo pipefail
CC="${FUZZ_CC:-clang}"
probe() {
  command -v "$CC" >/dev/null 2>&1 || return 1
  local d; d="$(mktemp -d)"
  printf '#include <stdint.h>\n#include <stddef.h>\nint LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { (void)d; (void)n; return 0; }\n' > "$d/p.c"
  "$CC" -fsanitize=fuzzer,address,undefined -o "$d/p" "$d/p.c" >/dev/null 2>&1
  local rc=$?; rm -rf "$d"; return $rc
}
if probe; then exit 0; fi
echo "geoslew: installing clang and libFuzzer (clang, libclang-rt-dev) through apt" >&2
SUDO=""
if [ "$(id -u)" != "0" ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq clang libclang-rt-dev >/dev/null
probe || { echo "geoslew: clang cannot link -fsanitize=fuzzer after the install" >&2; exit 1; }
"$CC" --version | head -1
