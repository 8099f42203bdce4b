#!/usr/bin/env bash
# Builds the container image without a Docker engine and smoke-tests it on loopback
# (../shared/notes/containers.md: podman + a base image made with mmdebstrap). Not part of
# CI (the build takes 5-25 min on 2 cores). Run from the repository root, as root, inside a
# private network namespace:
#   netns-run bash docker/smoke-test.sh            # build, then both smoke tests
#   HPPM_SMOKE_NO_BUILD=1 netns-run bash docker/smoke-test.sh   # test the built hppm:latest
# Needs: podman mmdebstrap uidmap fuse-overlayfs slirp4netns (Debian), openssl.
#
# `podman run` cannot run here (the OCI runtime's setrlimit is refused), so the image is
# mounted and its programs started in a chroot as the image's user (uid 10001), with the
# image's own loopback profile: what runs is the image's hppmd, hppm and libraries.
#  1. three hppmd from the image (own server id, map store and health file each): `hppm
#     status` lists all three, a 21-query batch is spread over them, an upload lands in all
#     three stores, the image's HEALTHCHECK command passes, SIGTERM exits 0;
#  2. the same three secured as docker/compose.yaml runs them (make-pki.sh identities, the
#     secure fragment): a planner-client plans and reads status, a map-operator uploads, a
#     planner-client cannot upload, a participant without identity finds no server.
set -euo pipefail
domain=${HPPM_SMOKE_DOMAIN:-75}
work=${HPPM_SMOKE_DIR:-build/container-smoke}
mkdir -p "$work"
work=$(cd "$work" && pwd)

if [[ -z "${HPPM_SMOKE_NO_BUILD:-}" ]]; then
  if ! podman image exists docker.io/library/debian:bookworm; then
    [[ -f "$work/bookworm.tar" ]] || mmdebstrap --variant=minbase bookworm "$work/bookworm.tar"
    podman import "$work/bookworm.tar" docker.io/library/debian:bookworm
    podman tag docker.io/library/debian:bookworm docker.io/library/debian:bookworm-slim
  fi
  # --format docker: the OCI format has no HEALTHCHECK (podman drops it with a warning).
  start=$(date +%s)
  podman build --format docker --isolation chroot --network host -f docker/Dockerfile \
    -t hppm:latest .
  echo "smoke: image built in $(( $(date +%s) - start )) s"
fi
podman image inspect hppm:latest --format 'smoke: image {{.Id}} {{.Size}} bytes; user {{.Config.User}}; healthcheck {{.Config.Healthcheck.Test}}'

c=$(podman create hppm:latest)
m=$(podman mount "$c")
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  podman umount "$c" > /dev/null 2>&1 || true
  podman rm "$c" > /dev/null 2>&1 || true
}
trap cleanup EXIT
fail() { echo "smoke: FAILED: $*"; exit 1; }
in_image() {  # in_image [VAR=value ...] program args: as the image's user, in the image
  chroot --userspec=10001:10001 "$m" env -i PATH=/opt/hppm/bin:/usr/bin:/bin HOME=/tmp "$@"
}
[[ -e "$m/opt/hppm/include" || -e "$m/opt/hppm/lib" ]] && fail "build-only files in the image"
loopback=file:///opt/hppm/share/hppm/cyclonedds-loopback.xml
secure=$loopback,file:///opt/hppm/share/hppm/security/cyclonedds-secure.xml

start_servers() {  # start_servers URI ID-PREFIX [VAR=value ...]
  local uri=$1 prefix=$2; shift 2
  pids=()
  for i in 1 2 3; do
    local health=/tmp/$prefix-$i.health
    [[ $i == 1 ]] && health=/tmp/hppmd.health  # the path the image's HEALTHCHECK tests
    # Not through in_image: $! must be hppmd itself (chroot and env exec it), not a subshell.
    chroot --userspec=10001:10001 "$m" env -i PATH=/opt/hppm/bin:/usr/bin:/bin HOME=/tmp \
      CYCLONEDDS_URI="$uri" "$@" HPPM_IDENTITY=hppmd-$i hppmd \
      --config /opt/hppm/share/hppm/hppmd.json --maps /opt/hppm/share/hppm/maps \
      --domain "$domain" --server-id hppmd-$i --map-store /tmp/$prefix-store-$i \
      --health-file "$health" > "$work/$prefix-$i.log" 2>&1 &
    pids+=($!)
  done
}
stop_servers() {
  kill -TERM "${pids[@]}"
  for p in "${pids[@]}"; do wait "$p" || fail "hppmd exit $? on SIGTERM"; done
  pids=()
}
upload_file() {  # a copy of a sample map under another id, inside the image
  sed "s/\"paper-200-s1\"/\"$1\"/" "$m/opt/hppm/share/hppm/maps/paper-200-s1.map.json" > "$m/tmp/$1.map.json"
  chmod 644 "$m/tmp/$1.map.json"
}
queries=/opt/hppm/share/hppm/maps/paper-200-s1.queries.json

echo "smoke: 1. three servers from the image, loopback, no security (domain $domain)"
rm -rf "$m"/tmp/plain-* "$m"/tmp/hppmd.health
start_servers "$loopback" plain
st=$(in_image CYCLONEDDS_URI=$loopback hppm --domain "$domain" status --timeout 30) || fail "status"
echo "$st" | head -1
grep -q "^3 servers on domain $domain (3 ready)" <<< "$st" || fail "status does not list 3 ready servers"
out=$(in_image CYCLONEDDS_URI=$loopback hppm --domain "$domain" plan --map paper-200-s1 --queries $queries --timeout 60) || fail "plan batch"
tail -1 <<< "$out"
grep -q "summary: 21/21 ok" <<< "$out" || fail "plan batch not 21/21 ok"
upload_file smoke-up
in_image CYCLONEDDS_URI=$loopback hppm --domain "$domain" maps upload /tmp/smoke-up.map.json --timeout 30 || fail "upload"
for i in 1 2 3; do [[ -f "$m/tmp/plain-store-$i/smoke-up.v1.hppm-map" ]] || fail "upload not in store $i"; done
in_image CYCLONEDDS_URI=$loopback hppm --domain "$domain" plan --map smoke-up --start 0,0 --goal 1,1 --timeout 30 > /dev/null || fail "plan on the upload"
st=$(in_image CYCLONEDDS_URI=$loopback hppm --domain "$domain" status --timeout 30)
echo "$st" | grep "requests:"
# The image's HEALTHCHECK command, as the image runs it (/bin/sh -c, user hppm).
hc=$(podman image inspect hppm:latest --format '{{index .Config.Healthcheck.Test 1}}' 2>/dev/null || true)
[[ -n "$hc" ]] || hc='test -f /tmp/hppmd.health && test $(( $(date +%s) - $(stat -c %Y /tmp/hppmd.health) )) -lt 10'
in_image sh -c "$hc" || fail "healthcheck of a running server"
stop_servers
echo "smoke: 1. passed (3 servers listed, 21/21 ok, upload in 3 stores, healthcheck, SIGTERM exit 0)"

echo "smoke: 2. the same three servers secured (make-pki.sh, the secure fragment)"
rm -rf "$m/tmp/pki" "$m"/tmp/secure-* "$m"/tmp/hppmd.health
bash "$m/opt/hppm/share/hppm/security/make-pki.sh" --out "$m/tmp/pki" --domains "$domain" --throwaway \
  server:hppmd-1 server:hppmd-2 server:hppmd-3 planner-client:planner map-operator:operator > /dev/null
chown -R 10001:10001 "$m/tmp/pki"
start_servers "$secure" secure HPPM_SECURITY_DIR=/tmp/pki
as() { local who=$1; shift; in_image CYCLONEDDS_URI=$secure HPPM_SECURITY_DIR=/tmp/pki HPPM_IDENTITY=$who "$@"; }
st=$(as planner hppm --domain "$domain" status --timeout 30) || fail "secured status"
grep -q "^3 servers on domain $domain (3 ready)" <<< "$st" || fail "secured status does not list 3 ready servers"
out=$(as planner hppm --domain "$domain" plan --map paper-200-s1 --queries $queries --timeout 60) || fail "secured plan"
grep -q "summary: 21/21 ok" <<< "$out" || fail "secured plan batch not 21/21 ok"
upload_file secure-up
as operator hppm --domain "$domain" maps upload /tmp/secure-up.map.json --timeout 30 || fail "operator upload"
for i in 1 2 3; do [[ -f "$m/tmp/secure-store-$i/secure-up.v1.hppm-map" ]] || fail "secured upload not in store $i"; done
if as planner hppm --domain "$domain" maps upload /tmp/secure-up.map.json --timeout 10 2> "$work/planner-upload.err"; then
  fail "a planner-client could upload"
fi
grep -q "Not Allowed By Security" "$work/planner-upload.err" || fail "planner upload: $(cat "$work/planner-upload.err")"
if in_image CYCLONEDDS_URI=$loopback hppm --domain "$domain" status --timeout 3 > /dev/null 2>&1; then
  fail "a participant without identity found a server"
fi
stop_servers
echo "smoke: 2. passed (planner plans 21/21 and sees 3 servers, operator upload in 3 stores, planner upload refused, no identity sees nothing)"
