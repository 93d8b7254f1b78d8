#!/usr/bin/env bash
# The scaling model's check (docs/scaling.md): one lockstep catch of N
# vehicles flown three ways, each process's CPU time summed per kind:
#   one    : one sim and every agent in one namespace
#   sims2  : --sims 2 in that namespace
#   split  : shard 0 + agents 0..N/2-1 in namespace h0, shard 1 + agents
#            N/2..N-1 in h1, the planner in a third, over veth + a bridge
#            (tests/distributed/lib.sh), i.e. half of every shard's vehicles
#            are across the "network".
#   bench/scale_netns.sh --bin BUILD/bin --src SOURCE_DIR [N] [VENDOR]
# Prints one line per way: wall, real-time factor, CPU per vehicle-step of the
# sims and of the agents (whole process lives, start-up included).
# Root (network namespaces). Exit 0, 1 (a run failed), 77 (skipped: no root / netns).
set -u -o pipefail
# shellcheck source=../tests/distributed/lib.sh
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/../tests/distributed/lib.sh"
kn_args "scale_netns.sh --bin DIR --src DIR [N] [VENDOR]" 3 "$@"
set -- "${KN_ARGS[@]}"
N=${1:-8} VENDOR=${2:-cyclone}
kn_workdir "${KN_WORK:-${TMPDIR:-/tmp}/kairos-scale-netns}"
SCEN="$KN_SRC/scenarios/catch.yaml"
HZ=$(getconf CLK_TCK)

# cpu_watch OUT PIDS_CMD: until the file $OUT.stop exists, every 0.2 s the
# cumulative utime+stime [ticks] of every kairos-sim / kairos-agent in the
# process list PIDS_CMD prints; the last value per pid is kept in OUT.
cpu_watch() {
  local out=$1; shift
  declare -A last=() kind=()
  while [ ! -e "$out.stop" ]; do
    for p in $("$@" 2>/dev/null); do
      [ -r /proc/$p/stat ] || continue
      local c; c=$(cat /proc/$p/comm 2>/dev/null) || continue
      case $c in kairos-sim|kairos-agent) ;; *) continue ;; esac
      local t; t=$(awk '{print $14 + $15}' /proc/$p/stat 2>/dev/null) || continue
      [ -n "$t" ] && { last[$p]=$t; kind[$p]=$c; }
    done
    sleep 0.2
  done
  : >"$out"
  for p in "${!last[@]}"; do echo "${kind[$p]} ${last[$p]}" >>"$out"; done
}
ns_pids() { for ns in "$@"; do ip netns pids "$ns"; done; }

report() {  # WAY CPUFILE METRICS_DIR... 
  local way=$1 cpu=$2; shift 2
  local steps wall rtf
  steps=$(jq -r '.steps' "$1/metrics.json"); wall=$(jq -r '.wall_s' "$1/metrics.json")
  rtf=$(jq -r '.realtime_factor' "$1/metrics.json")
  awk -v way="$way" -v hz="$HZ" -v n="$N" -v steps="$steps" -v wall="$wall" -v rtf="$rtf" '
    { c[$1] += $2 }
    END { vs = n * steps; printf "%-6s N=%d wall %.2f s rtf %.3f  sims %.1f us/vehicle-step  agents %.1f us/vehicle-step\n",
          way, n, wall, rtf, c["kairos-sim"] / hz / vs * 1e6, c["kairos-agent"] / hz / vs * 1e6 }' "$cpu"
}

fly_local() {  # WAY [kairos run args]: the whole run in namespace "solo"
  local way=$1; shift
  cpu_watch "$KN_WORK/$way.cpu" ns_pids "$(kn_ns solo)" &
  local w=$!
  ip netns exec "$(kn_ns solo)" timeout -k 3 600 "$KN_BIN/kairos" run "$SCEN" --agents "$N" --dds "$VENDOR" --mode lockstep --domain 61 --no-plot \
    --out "$KN_WORK/$way" "$@" >"$KN_LOGDIR/$way.log" 2>&1
  local rc=$?
  touch "$KN_WORK/$way.cpu.stop"; wait $w
  [ $rc = 0 ] || { tail -3 "$KN_LOGDIR/$way.log"; return 1; }
  report "$way" "$KN_WORK/$way.cpu" "$KN_WORK/$way"
}

kn_require
kn_install_traps
kn_stale_cleanup
fail=0
kn_hub_up
kn_host_add solo 9
fly_local one || fail=1
fly_local sims2 --sims 2 || fail=1

kn_host_add planner 2
kn_host_add h0 3
kn_host_add h1 4
half=$((N / 2))
cpu_watch "$KN_WORK/split.cpu" ns_pids "$(kn_ns h0)" "$(kn_ns h1)" &
w=$!
common=(--agents "$N" --sims 2 --dds "$VENDOR" --mode lockstep --domain 62 --no-plot)
kn_spawn split-planner "$(kn_ns planner)" 600 "$KN_BIN/kairos" run "$SCEN" --only planner "${common[@]}" --out "$KN_WORK/split/planner"
kn_spawn split-h0 "$(kn_ns h0)" 600 "$KN_BIN/kairos" run "$SCEN" --only "sim=0,agents=0-$((half - 1))" "${common[@]}" --out "$KN_WORK/split/h0"
kn_spawn split-h1 "$(kn_ns h1)" 600 "$KN_BIN/kairos" run "$SCEN" --only "sim=1,agents=$half-$((N - 1))" "${common[@]}" --out "$KN_WORK/split/h1"
for a in split-planner split-h0 split-h1; do kn_wait "$a" || { kn_log "$a failed"; tail -3 "$KN_LOGDIR/$a.log" >&2; fail=1; }; done
touch "$KN_WORK/split.cpu.stop"; wait $w
m0=$(find "$KN_WORK/split/h0" -name metrics.json | head -1)
[ -n "$m0" ] && report split "$KN_WORK/split.cpu" "$(dirname "$m0")" || fail=1
exit $fail
