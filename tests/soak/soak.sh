#!/usr/bin/env bash
# Soak test (issue 11; not in CI): HPPM_SOAK_MINUTES (default 30) of mixed map uploads, plan
# batches, cancelled batches (SIGINT to the CLI) and server restarts against one hppmd, with
# the server's RSS sampled every minute. Bounded: at most 16 map ids (2 versions each), every
# CLI call under `timeout`, one batch in flight at a time plus one upload.
#
#   netns-run bash tests/soak/soak.sh            # loopback only, private network namespace
#   HPPM_SOAK_MINUTES=10 BUILD_DIR=build HPPM_SOAK_DOMAIN=99 HPPM_SOAK_RESTART_MIN=5 ...
#   HPPM_SOAK_SERVER_WRAPPER="heaptrack -o /tmp/soak-heap"   runs hppmd under a profiler
#                                                            (RSS is still hppmd's own)
#
# Prints one line per minute (RSS, server generation, operations and CLI exit codes so far)
# and a summary; exits 1 if the server crashed, a CLI call hung (timeout) or exited with a
# code outside the documented ones, or the RSS at the end of a server generation grew by
# more than HPPM_SOAK_MAX_GROWTH_MIB (default 64) over its value after the first minute.
set -euo pipefail
cd "$(dirname "$0")/../.."
minutes=${HPPM_SOAK_MINUTES:-30}
domain=${HPPM_SOAK_DOMAIN:-99}
restart_min=${HPPM_SOAK_RESTART_MIN:-5}
max_growth=${HPPM_SOAK_MAX_GROWTH_MIB:-64}
b=${BUILD_DIR:-build}
export CYCLONEDDS_URI=file://$PWD/config/cyclonedds-loopback.xml
work=$(mktemp -d "${TMPDIR:-/tmp}/hppm-soak.XXXXXX")
# Private copies: a rebuild of the build dir during the soak must not swap the programs.
cp "$b/client/cli/hppm" "$b/server/hppmd" "$work/"
hppm=$work/hppm
hppmd=$work/hppmd
maps=tests/data/maps
echo "soak: $minutes min, domain $domain, restart every $restart_min min, work dir $work"

# Map variants: the sample maps under 16 ids.
python3 - "$maps" "$work" <<'PY'
import json, sys
src, dst = sys.argv[1], sys.argv[2]
names = ['paper-200-s1', 'paper-2000-s1', 'narrow-s1', 'enclosed-s1']
for i in range(16):
    m = json.load(open(f'{src}/{names[i % 4]}.map.json'))
    m['name'] = f'soak-{i}'
    json.dump(m, open(f'{dst}/soak-{i}.map.json', 'w'))
    q = json.load(open(f'{src}/{names[i % 4]}.queries.json'))
    q['map'] = f'soak-{i}'
    q['queries'] = (q['queries'] * 10)[:100]
    json.dump(q, open(f'{dst}/soak-{i}.queries.json', 'w'))
PY

pid=0
rss_pid=0
gen=0
start_server() {
  gen=$((gen + 1))
  # shellcheck disable=SC2086
  ${HPPM_SOAK_SERVER_WRAPPER:-} "$hppmd" --domain "$domain" --workers 2 >"$work/hppmd-$gen.log" 2>&1 &
  pid=$!
  rss_pid=$pid
  for _ in $(seq 600); do
    if grep -q "hppmd ready" "$work/hppmd-$gen.log" 2>/dev/null; then
      # Under a wrapper, $pid is the wrapper: sample the process running our hppmd copy.
      for p in $(pgrep -f -- "$hppmd --domain"); do
        [[ "$(readlink "/proc/$p/exe")" == "$hppmd" ]] && rss_pid=$p
      done
      return 0
    fi
    sleep 0.1
  done
  echo "soak: hppmd not ready"; exit 1
}
stop_server() {
  kill -TERM "$pid" 2>/dev/null || true
  local rc=0
  wait "$pid" || rc=$?
  if ((rc != 0)); then echo "soak: hppmd generation $gen exited $rc"; failed=1; fi
}
rss_mib() { awk '/VmRSS/ {printf "%.1f", $2 / 1024}' "/proc/$rss_pid/status" 2>/dev/null || echo 0; }

declare -A codes=()
ops=0
failed=0
cli() {  # cli TIMEOUT ARGS...: runs hppm, records its exit code
  local t=$1 rc=0
  shift
  timeout -s KILL "$t" "$hppm" --domain "$domain" "$@" >/dev/null 2>>"$work/cli.err" || rc=$?
  codes[$rc]=$(( ${codes[$rc]:-0} + 1 ))
  ops=$((ops + 1))
  case $rc in 0|1|3|5|6|130|143) ;; *) echo "soak: hppm $* exited $rc"; failed=1 ;; esac
}

start_server
t0=$SECONDS
next_sample=60
next_restart=$((restart_min * 60))
gen_first_rss=""
# The growth bound applies to every server generation, the last one too (a run without a
# restart, or one ending mid-generation, is checked at its end).
check_growth() {
  if [[ -n "$gen_first_rss" ]] && awk -v a="$1" -v f="$gen_first_rss" -v m="$max_growth" 'BEGIN{exit !(a - f > m)}'; then
    echo "soak: generation $gen grew from $gen_first_rss to $1 MiB"; failed=1
  fi
}
declare -a samples=()
i=0
while ((SECONDS - t0 < minutes * 60)); do
  k=$((RANDOM % 16))
  case $((i % 4)) in
    0) cli 60 maps upload "$work/soak-$k.map.json" --timeout 10 ;;
    1|2) cli 120 plan --map "soak-$k" --queries "$work/soak-$k.queries.json" --json --timeout 10 ;;
    3) # a batch cancelled after a moment (SIGINT), as Ctrl-C would: exit 130, or the
       # batch's own code when it finished first
       timeout --preserve-status -s INT 0.$((RANDOM % 9 + 1)) "$hppm" --domain "$domain" plan --map "soak-$k" \
         --queries "$work/soak-$k.queries.json" --json >/dev/null 2>>"$work/cli.err" && rc=0 || rc=$?
       codes[$rc]=$(( ${codes[$rc]:-0} + 1 )); ops=$((ops + 1)) ;;
  esac
  i=$((i + 1))
  if ! kill -0 "$pid" 2>/dev/null; then echo "soak: hppmd (generation $gen) died"; failed=1; break; fi
  el=$((SECONDS - t0))
  if ((el >= next_sample)); then
    r=$(rss_mib)
    samples+=("$((el / 60)) $r $gen")
    [[ -z "$gen_first_rss" ]] && gen_first_rss=$r
    codes_s=$(for c in "${!codes[@]}"; do printf '%s:%s ' "$c" "${codes[$c]}"; done)
    echo "soak: minute $((el / 60)): hppmd rss $r MiB (generation $gen), $ops CLI calls, exit codes { $codes_s}"
    next_sample=$((next_sample + 60))
  fi
  if ((el >= next_restart)); then
    r=$(rss_mib)
    check_growth "$r"
    echo "soak: restarting hppmd (generation $gen, rss $r MiB at the end)"
    stop_server
    start_server
    gen_first_rss=""
    next_restart=$((next_restart + restart_min * 60))
  fi
done
r=$(rss_mib)
echo "soak: end: hppmd rss $r MiB (generation $gen)"
check_growth "$r"
stop_server
echo "soak: RSS samples (minute MiB generation):"
printf '  %s\n' "${samples[@]}"
codes_s=$(for c in "${!codes[@]}"; do printf '%s:%s ' "$c" "${codes[$c]}"; done)
echo "soak: $ops CLI calls, exit codes { $codes_s}, $gen server generations"
if ((failed)); then echo "soak: FAILED (logs in $work)"; exit 1; fi
rm -rf "$work"
echo "soak: passed"
