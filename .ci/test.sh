#!/usr/bin/env bash
# The README's test command: installs missing Debian packages, builds everything and runs
# every test through ctest. Randomised sweeps take their size from HPPM_PROPERTY_CASES
# (small by default and in CI; raise it by hand).
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/install-deps.sh
BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD_DIR" -j"$(nproc)"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$(nproc)" --timeout 600
