#!/usr/bin/env bash
# Minimise fuzz/corpus/<harness>/ over the three configurations (`make fuzz` runs it last):
# merge (-merge=1) the corpus into an empty directory with the float binary, then add what
# the soft and double binaries see as new coverage; named regression inputs (regress-*)
# are always kept. Binaries: $BUILD/fuzz-<config>/fuzz_<harness>.
set -uo pipefail
: "${BUILD:=build}" "${FUZZ_MAX_LEN:=512}" "${FUZZ_TIMEOUT:=25}"
: "${FUZZ_CONFIGS:=float soft double}"
: "${FUZZ_HARNESSES:=status gsmath quat coning natural spin plan planner track fsw}"
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=0"
for h in $FUZZ_HARNESSES; do
  old="fuzz/corpus/$h"
  [ -d "$old" ] || continue
  new="$BUILD/fuzz-min/$h"
  rm -rf "$new"; mkdir -p "$new" "$BUILD/fuzz-min/artifacts"
  for c in $FUZZ_CONFIGS; do
    "$BUILD/fuzz-$c/fuzz_$h" -merge=1 -max_len="$FUZZ_MAX_LEN" -timeout="$FUZZ_TIMEOUT" \
      -artifact_prefix="$BUILD/fuzz-min/artifacts/" "$new" "$old" > "$BUILD/fuzz-min/$h-$c.log" 2>&1 || true
  done
  cp "$old"/regress-* "$new"/ 2>/dev/null || true
  if [ -n "$(ls -A "$new")" ]; then rm -rf "$old"; mv "$new" "$old"; fi
  echo "fuzz corpus $h: $(ls "$old" | wc -l) inputs, $(cat "$old"/* | wc -c) bytes"
done
