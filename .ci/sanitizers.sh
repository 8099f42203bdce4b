#!/usr/bin/env bash
# Sanitizer lanes (issue 11), by hand (not yet called by .ci/run). Each lane has its
# own build dir and prints its wall time; any finding fails the lane (UBSan is fatal, see the
# top CMakeLists).
#   asan  ASan+UBSan (gcc, RelWithDebInfo): builds everything but the benchmarks and runs
#         every unit, integration and system test (the system tests run the sanitized hppmd
#         and hppm too).
#   tsan  TSan (gcc): the concurrency tests — worker pool, job queue/scheduler, job runner,
#         the client library (receive thread, futures, callbacks) and the client-driven system
#         tests with a TSan hppmd. Reports inside Debian's uninstrumented libddsc are
#         suppressed (tests/system/tsan-cyclonedds.supp); ours stay on.
#   fuzz  clang libFuzzer: each harness of tests/fuzz for HPPM_FUZZ_SECONDS (default 20) on
#         a scratch copy of its seed corpus (tests/fuzz/fuzz.sh).
# HPPM_SANITIZER_LANES selects lanes (default "asan tsan fuzz"); SAN_BUILD_ROOT the build
# dirs' parent (default .). The tests honour HPPM_PROPERTY_CASES as in the plain lane.
set -euo pipefail
cd "$(dirname "$0")/.."
root=${SAN_BUILD_ROOT:-.}
lanes=${HPPM_SANITIZER_LANES:-"asan tsan fuzz"}
jobs=$(nproc)
supp_dir=$PWD/tests/system
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1:strict_string_checks=1:detect_stack_use_after_return=0"
export LSAN_OPTIONS="suppressions=$supp_dir/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export TSAN_OPTIONS="suppressions=$supp_dir/tsan-cyclonedds.supp:halt_on_error=1:second_deadlock_stack=1"

HPPM_DEPS=sanitizers bash .ci/install-deps.sh
lane_times=()
timed() {  # timed NAME CMD...: runs CMD, records its wall time
  local name=$1 t0=$SECONDS
  shift
  echo "=== sanitizer lane $name: $*"
  "$@"
  lane_times+=("$name $((SECONDS - t0)) s")
  echo "=== sanitizer lane $name: passed in $((SECONDS - t0)) s"
}

asan() {
  local b=$root/build-asan
  cmake -S . -B "$b" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHPPM_SANITIZE=address \
        -DHPPM_BUILD_BENCH=OFF >/dev/null
  cmake --build "$b" -j"$jobs"
  ctest --test-dir "$b" -L 'unit|integration|system' --output-on-failure -j"$jobs" --timeout 900
}

# The concurrency tests: ctest name patterns (gtest Suite.Name).
tsan_tests='WorkerPool|JobScheduler|Queue|Dedupe|JobRunner|Client\.|ClientSystem|CliFaults|Hardening'
tsan() {
  local b=$root/build-tsan
  cmake -S . -B "$b" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHPPM_SANITIZE=thread \
        -DHPPM_BUILD_BENCH=OFF >/dev/null
  cmake --build "$b" -j"$jobs" --target test_model test_server test_client test_client_system \
        test_system_hardening hppmd hppm_cli
  ctest --test-dir "$b" -R "$tsan_tests" --output-on-failure -j"$jobs" --timeout 900
}

fuzz() {
  bash tests/fuzz/fuzz.sh "$root/build-fuzz"
}

for lane in $lanes; do timed "$lane" "$lane"; done
printf 'sanitizer lanes: %s\n' "${lane_times[@]}"
