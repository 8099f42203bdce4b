#!/usr/bin/env bash
# Sanitizer lanes (issue 11), run by .ci/run after the README's test command. Each lane prints
# its wall time; any finding fails the lane (UBSan is fatal, see the top CMakeLists).
#   asan  ASan+UBSan (clang 14, -O1, libstdc++ assertions on), one build for two lanes: every
#         unit, integration and system test (the system tests run the sanitized hppmd and
#         hppm too; the fuzz *_replay tests replay the seed corpus and regressions), and the
#         libFuzzer harnesses (HPPM_BUILD_FUZZ=ON adds -fsanitize=fuzzer-no-link, so the one
#         build serves the fuzz lane as well).
#   tsan  TSan (clang 14): the concurrency tests — worker pool, job queue/scheduler, dedupe,
#         job runner, the client library (receive thread, futures, callbacks) and the
#         client-driven and CLI system tests with a TSan hppmd. Reports inside Debian's
#         uninstrumented libddsc are suppressed (tests/system/tsan-cyclonedds.supp); ours
#         stay on. Not the map memory budget tests: under TSan the allocation meter is off
#         (TSan owns operator new/delete; server/src/memory_meter.cpp).
#   fuzz  each harness of tests/fuzz for HPPM_FUZZ_SECONDS (default 15 here; 20 by hand) on a
#         scratch copy of its seed corpus (tests/fuzz/fuzz.sh), from the asan lane's build.
# The split (why not everything under TSan): the TSan build of the whole tree and the
# algorithmic unit tests under TSan (single-threaded code, 5-15x slower) do not fit CI's 40
# minutes on 2 cores next to the plain lane; every test runs under ASan+UBSan, the tests
# that start threads also under TSan.
# Budget (2 cores, fresh build dirs, CCACHE_DISABLE=1, measured 2026-12-19 on the shared
# 2-core box at load 6-12, so wall times there were 1.5-3x the idle ones): asan build 963 s
# CPU (user+sys), asan tests 166 s CPU / 4.0 min wall, tsan build 451 s CPU, tsan tests
# 0.6 min wall, fuzz 6 x 15 s = 1.7 min wall. On 2 idle cores about 8 + 3 + 4 + 1 + 2 = 18
# min, next to the plain lane's 8-12 min: within CI's 40 minutes.
# HPPM_SANITIZER_LANES selects lanes (default "asan tsan fuzz"; "" skips them all);
# SAN_BUILD_ROOT the build dirs' parent (default .). The tests honour HPPM_PROPERTY_CASES as
# in the plain lane.
set -euo pipefail
cd "$(dirname "$0")/.."
root=${SAN_BUILD_ROOT:-.}
lanes=${HPPM_SANITIZER_LANES-"asan tsan fuzz"}
jobs=$(nproc)
supp_dir=$PWD/tests/system
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1:strict_string_checks=1:detect_stack_use_after_return=0"
export LSAN_OPTIONS="suppressions=$supp_dir/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export TSAN_OPTIONS="suppressions=$supp_dir/tsan-cyclonedds.supp:halt_on_error=1:second_deadlock_stack=1"
[[ -z "$lanes" ]] && { echo "sanitizer lanes: none selected"; exit 0; }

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

# -O1 with line tables: about half the compile time of -O2 -g, stack traces keep file:line.
san_flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo
           "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only"
           "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only"
           -DHPPM_BUILD_BENCH=OFF)

asan_build() {
  local b=$root/build-asan
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$b" "${san_flags[@]}" -DHPPM_BUILD_FUZZ=ON \
    -DCMAKE_CXX_FLAGS=-D_GLIBCXX_ASSERTIONS >/dev/null
  cmake --build "$b" -j"$jobs"
}
asan() {
  asan_build
  # install_consumer builds an outside project against the installed (instrumented) library
  # with plain flags: a packaging check, covered by the plain lane.
  ctest --test-dir "$root/build-asan" -L 'unit|integration|system' -E '^install_consumer$' \
        --output-on-failure -j"$jobs" --timeout 900
}

# The concurrency tests: ctest name patterns (gtest Suite.Name).
tsan_tests='WorkerPool|JobScheduler|BoundedQueue|Dedupe|Client\.|ClientSystem|CliFaults|Hardening\.Hostile|ServerLoad|ServerLifecycle|LatticeRounds|Shortening\.Joints|RobustStrategy\.(LargeMapPath|PoolOfAnySize)'
tsan() {
  local b=$root/build-tsan
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$b" "${san_flags[@]}" -DHPPM_SANITIZE=thread \
    >/dev/null
  cmake --build "$b" -j"$jobs" --target test_model test_strategy test_server test_client \
        test_client_system test_system_hardening test_system_server hppmd hppm_cli
  ctest --test-dir "$b" -R "$tsan_tests" --output-on-failure -j"$jobs" --timeout 900
}

fuzz() {
  [[ -f "$root/build-asan/CMakeCache.txt" ]] || asan_build
  HPPM_FUZZ_SECONDS=${HPPM_FUZZ_SECONDS:-15} bash tests/fuzz/fuzz.sh "$root/build-asan"
}

for lane in $lanes; do timed "$lane" "$lane"; done
printf 'sanitizer lanes: %s\n' "${lane_times[@]}"
