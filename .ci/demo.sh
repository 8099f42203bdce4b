#!/usr/bin/env bash
# The README's main job: installs missing Debian packages, builds (Release, ./build), plans a
# path on the shipped sample map paper-200-s1 from (0,0) to (1,1), prints the result and
# writes a picture of it to out/demo.svg (and out/demo.png when rsvg-convert is available).
#
# The planning step is one function (plan_demo) so that it can be pointed at the hppmd
# service instead of --local without touching the rest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/install-deps.sh
BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD_DIR" -j"$(nproc)" --target hppm_cli

HPPM="$BUILD_DIR/client/cli/hppm"
MAP=tests/data/maps/paper-200-s1.map.json
mkdir -p out

plan_demo() {
  # Human-readable summary, then the same result as a map-v1 JSON line; the SVG picture.
  "$HPPM" plan --local --map "$MAP" --start 0,0 --goal 1,1 --svg out/demo.svg "$@"
  "$HPPM" plan --local --map "$MAP" --start 0,0 --goal 1,1 --json "$@"
}

status=0
plan_demo || status=$?
if command -v rsvg-convert >/dev/null 2>&1; then
  rsvg-convert -o out/demo.png out/demo.svg && echo "png written to out/demo.png"
fi
exit "$status"
