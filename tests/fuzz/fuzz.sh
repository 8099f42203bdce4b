#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang (ASan+UBSan) and runs each for HPPM_FUZZ_SECONDS
# (default 20) on a scratch copy of its seed corpus (the repo's corpus is not modified).
# Fails on the first crash, leak, timeout (HPPM_FUZZ_TIMEOUT s per input, default 10) or
# out-of-memory (2 GB); the crash input is left in the scratch folder and named in the log.
#   bash tests/fuzz/fuzz.sh [BUILD_DIR]     (default build-fuzz)
#   HPPM_FUZZ_HARNESSES="fuzz_map_json ..."  a subset
#   HPPM_FUZZ_RUNS=N                         stop each after N executions instead (by hand:
#                                            HPPM_FUZZ_RUNS=1000000 HPPM_FUZZ_SECONDS=0)
set -euo pipefail
cd "$(dirname "$0")/../.."
b=${1:-build-fuzz}
seconds=${HPPM_FUZZ_SECONDS:-20}
runs=${HPPM_FUZZ_RUNS:--1}
harnesses=${HPPM_FUZZ_HARNESSES:-"fuzz_map_json fuzz_query_json fuzz_grid_yaml fuzz_grid_image fuzz_movingai fuzz_dds_cdr"}
# A build dir already configured with HPPM_BUILD_FUZZ=ON (the asan lane of .ci/sanitizers.sh
# builds the harnesses together with the tests) is used as it is.
if ! grep -qs '^HPPM_BUILD_FUZZ:BOOL=ON' "$b/CMakeCache.txt"; then
  CC=${FUZZ_CC:-clang-14} CXX=${FUZZ_CXX:-clang++-14} cmake -S . -B "$b" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DHPPM_BUILD_FUZZ=ON -DHPPM_BUILD_TESTS=OFF -DHPPM_BUILD_BENCH=OFF >/dev/null
fi
# shellcheck disable=SC2086
cmake --build "$b" -j"$(nproc)" --target $harnesses
scratch=$(mktemp -d "${TMPDIR:-/tmp}/hppm-fuzz.XXXXXX")
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
for h in $harnesses; do
  mkdir -p "$scratch/$h"
  cp -r tests/fuzz/corpus/"$h"/. "$scratch/$h/"
  args=(-max_len=65536 -timeout="${HPPM_FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048 -runs="$runs"
        -artifact_prefix="$scratch/$h-" -print_final_stats=1)
  if ((seconds > 0)); then args+=(-max_total_time="$seconds"); fi
  echo "fuzz: $h (${seconds}s, runs $runs)"
  if ! "$b/tests/fuzz/$h" "${args[@]}" "$scratch/$h" > "$scratch/$h.log" 2>&1; then
    tail -60 "$scratch/$h.log"
    echo "fuzz: $h FAILED; inputs and log in $scratch"
    exit 1
  fi
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$scratch/$h.log" | sed "s/^/fuzz: $h /"
done
rm -rf "$scratch"
