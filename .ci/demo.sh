#!/usr/bin/env bash
# The README's main job: installs missing Debian packages, builds (Release, ./build), starts
# the hppmd server with the default config (config/hppmd.json) and the sample maps
# (tests/data/maps) on the loopback DDS profile, asks it through the CLI for a path on
# paper-200-s1 from (0,0) to (1,1), prints the result, writes a picture of it to
# out/demo.svg (and out/demo.png when rsvg-convert is available), and stops the server
# cleanly (SIGTERM; its exit status is checked). HPPM_DEMO_DOMAIN picks the DDS domain.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/install-deps.sh
BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD_DIR" -j"$(nproc)" --target hppm_cli hppmd

HPPM="$BUILD_DIR/client/cli/hppm"
HPPMD="$BUILD_DIR/server/hppmd"
export CYCLONEDDS_URI="file://$PWD/config/cyclonedds-loopback.xml"
DOMAIN=${HPPM_DEMO_DOMAIN:-77}
mkdir -p out

"$HPPMD" --config config/hppmd.json --maps tests/data/maps --domain "$DOMAIN" \
  2> out/hppmd.log > /dev/null &
server_pid=$!
stop_server() {
  kill -TERM "$server_pid" 2>/dev/null || true
  local rc=0
  wait "$server_pid" || rc=$?
  echo "hppmd stopped (exit $rc; log in out/hppmd.log)"
  return "$rc"
}
trap 'stop_server || true' EXIT
"$HPPM" --domain "$DOMAIN" status --timeout 30

plan_demo() {
  # Human-readable summary, then the same result as a map-v1 JSON line; the SVG picture.
  "$HPPM" --domain "$DOMAIN" plan --map paper-200-s1 --start 0,0 --goal 1,1 --svg out/demo.svg "$@"
  "$HPPM" --domain "$DOMAIN" plan --map paper-200-s1 --start 0,0 --goal 1,1 --json "$@"
}

status=0
plan_demo || status=$?
trap - EXIT
stop_server || status=$?
if command -v rsvg-convert >/dev/null 2>&1; then
  rsvg-convert -o out/demo.png out/demo.svg && echo "png written to out/demo.png"
fi
exit "$status"
