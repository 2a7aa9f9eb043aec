#!/usr/bin/env bash
# `make fuzz`: run every libFuzzer harness FUZZ_SECONDS in each configuration (one process,
# one job at a time), then merge the new inputs that add coverage into fuzz/corpus/<harness>/
# (-merge=1, with the committed harness binaries in $BUILD/fuzz-<config>/, so that an input
# that crashes them never enters the corpus). Prints the executions from libFuzzer's final
# stats per harness and configuration and writes them to $BUILD/fuzz-stats.tsv.
# Environment: FUZZ_SECONDS FUZZ_MAX_LEN FUZZ_TIMEOUT FUZZ_CONFIGS FUZZ_HARNESSES BUILD, and
# FUZZ_BIN_PREFIX (binaries $FUZZ_BIN_PREFIX-<config>/fuzz_<h>; default $BUILD/fuzz).
set -uo pipefail
: "${FUZZ_SECONDS:=60}" "${FUZZ_MAX_LEN:=512}" "${FUZZ_TIMEOUT:=25}" "${BUILD:=build}"
: "${FUZZ_CONFIGS:=float soft double}"
: "${FUZZ_HARNESSES:=status gsmath quat coning natural spin plan planner track fsw}"
: "${FUZZ_BIN_PREFIX:=$BUILD/fuzz}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=0"
stats="$BUILD/fuzz-stats.tsv"
printf 'harness\tconfig\tseconds\texecutions\tstatus\n' > "$stats"
total=0
fail=0
for c in $FUZZ_CONFIGS; do
  for h in $FUZZ_HARNESSES; do
    bin="$FUZZ_BIN_PREFIX-$c/fuzz_$h"
    work="$BUILD/fuzz-$c/work/$h"
    art="$BUILD/fuzz-$c/artifacts/$h"
    log="$BUILD/fuzz-$c/logs/$h.log"
    mkdir -p "$work" "$art" "$(dirname "$log")" "fuzz/corpus/$h"
    "$bin" "$work" "fuzz/corpus/$h" -max_total_time="$FUZZ_SECONDS" -max_len="$FUZZ_MAX_LEN" \
      -timeout="$FUZZ_TIMEOUT" -rss_limit_mb=1024 -print_final_stats=1 \
      -artifact_prefix="$art/" > "$log" 2>&1
    rc=$?
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$')
    execs=${execs:-0}
    total=$((total + execs))
    if [ $rc -eq 0 ]; then st=ok; else st="FINDING (rc $rc, $art/)"; fail=1; fi
    printf '%s\t%s\t%s\t%s\t%s\n' "$h" "$c" "$FUZZ_SECONDS" "$execs" "$st" >> "$stats"
    printf 'fuzz %-8s %-6s %8s s %12s executions  %s\n' "$h" "$c" "$FUZZ_SECONDS" "$execs" "$st"
    # keep the corpus minimal: only inputs that add coverage for the committed binary
    "$BUILD/fuzz-$c/fuzz_$h" -merge=1 -max_len="$FUZZ_MAX_LEN" -timeout="$FUZZ_TIMEOUT" -artifact_prefix="$art/merge-" \
      "fuzz/corpus/$h" "$work" >> "$log.merge" 2>&1 || true
    rm -rf "$work"
  done
done
printf 'total\tall\t-\t%s\t-\n' "$total" >> "$stats"
echo "fuzz: $total executions in total; corpus $(du -sk fuzz/corpus | cut -f1) KB ($stats)"
exit $fail
