#!/usr/bin/env bash
# kairos distributed tests in network namespaces (ctest label `distributed`).
#
#   run.sh --bin BUILD/bin --src SOURCE_DIR CASE [ARGS...]
#
# Cases:
#   setup                       remove stale kairos-<pid>-* namespaces of crashed runs
#   ping                        RTT/loss through the relay vs configured (kairos-netping)
#   probe WRITER READER direct|impaired
#                               kairos-dds-probe writer in one namespace, reader in another
#   catch VENDORS               catch.yaml over 4 namespaces (sim | planner | agent 0 | agent 1)
#   catch-peers VENDORS         the same with --discovery peers --peers <the 4 addresses> (no multicast)
#   lockstep-impaired VENDORS   catch-short.yaml, the sim's link at 5 ms one-way / 1 % loss:
#                               byte-identical trajectory to the in-process run
#   n8 VENDORS                  8 agents spread over 4 namespaces
#   subnets                     two hosts on two subnets behind a router: discovery needs peer lists
#   subnets-run VENDOR          the same two hosts: `kairos run --only sim,planner` | `--only agents=0-1`
#   netpoint VENDORS D L SEED [SCENARIO [JITTER_MS [RUN_ARGS...]]]
#                               realtime catch, the sim's link at D ms one-way (+- JITTER_MS) / L % loss;
#                               RUN_ARGS go to every `kairos run` (e.g. --playout-steps N) (kairos-bench network)
#   record VENDOR               catch-short.yaml, sim | planner | agents 0-1 (with --record) in three
#                               namespaces: the agents' host records every state, command and plan
#   check-clean                 no kairos namespaces, relays or processes left (fixture cleanup)
# VENDORS: cyclone | fastdds | mixed (sim cyclone, planner fastdds, agent 0 fastdds, agent 1 cyclone)
#
# Exit: 0 pass, 1 fail, 77 skip (no root / no netns / binary missing).
set -u -o pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=lib.sh
source "$HERE/lib.sh"
usage="run.sh --bin DIR --src DIR CASE [ARGS]"
kn_args "$usage" 2 "$@"
set -- "${KN_ARGS[@]}"
[ $# -ge 1 ] || { echo "usage: $usage" >&2; exit 2; }
CASE=$1
shift

kn_workdir "${KN_WORK:-${TMPDIR:-/tmp}/kairos-dist}/$CASE${1:+-$1}${2:+-$2}${3:+-$3}"

need_bin() {
  local b
  for b in "$@"; do [ -x "$KN_BIN/$b" ] || kn_skip "$b not built in $KN_BIN"; done
}

# Vendor of each role for a VENDORS spec: sets V_SIM V_PLANNER V_AGENT[i].
declare -a V_AGENT
vendors() {
  local spec=$1 n=${2:-2} i
  case $spec in
    cyclone | fastdds)
      V_SIM=$spec V_PLANNER=$spec
      for ((i = 0; i < n; i++)); do V_AGENT[i]=$spec; done ;;
    mixed)
      V_SIM=cyclone V_PLANNER=fastdds
      for ((i = 0; i < n; i++)); do if ((i % 2 == 0)); then V_AGENT[i]=fastdds; else V_AGENT[i]=cyclone; fi; done ;;
    *) echo "unknown vendor spec '$spec' (cyclone|fastdds|mixed)" >&2; exit 2 ;;
  esac
}

# ---------------------------------------------------------------------------
case_setup() {
  kn_stale_cleanup
  echo "setup: no stale kairos namespaces left"
}

# ---------------------------------------------------------------------------
# RTT and loss through the relay, against a plain bridge port and a relay that
# adds nothing. One relay on the path: a host's veth <-> relay <-> bridge.
case_ping() {
  need_bin kairos-netem kairos-netping
  kn_hub_up
  kn_host_add a0 1                                        # client, plain
  kn_host_add plain 2                                     # plain bridge port
  kn_host_add zero 3 --delay 0                            # relay, no impairment
  kn_host_add imp 4 --delay 5ms --loss 1% --seed 7        # relay: 5 ms each way, 1 % each way
  kn_host_add jit 5 --delay 5ms --jitter 2ms --reorder --seed 8  # relay: 5 +- 2 ms each way (uniform; --reorder:
  # without it the relay keeps FIFO order, and the wait behind earlier frames biases the delay upwards)
  kn_host_add rate 6 --rate-ba 4mbit --max-backlog 50ms   # relay: 4 Mbit/s towards the host only
  local h
  for h in plain zero imp jit rate; do
    kn_spawn "srv-$h" "$(kn_ns $h)" 60 "$KN_BIN/kairos-netping" --server --port 7777 --duration-s 50
    kn_wait_line "srv-$h" READY 5 || kn_die "netping server in $h"
  done
  # Warm-up (ARP), then the measurements in parallel.
  for h in plain zero imp jit rate; do
    ip netns exec "$(kn_ns a0)" timeout 10 "$KN_BIN/kairos-netping" --client "$(kn_ip "$(octet_of $h)")" --port 7777 \
      --count 3 --interval-ms 20 --wait-ms 200 >/dev/null || kn_die "no reply from $h"
  done
  kn_relay_stats imp >/dev/null  # counters before the measured run
  local n=3000
  for h in plain zero imp jit; do
    kn_spawn "ping-$h" "$(kn_ns a0)" 30 "$KN_BIN/kairos-netping" --client "$(kn_ip "$(octet_of $h)")" --port 7777 \
      --count $n --interval-ms 1 --wait-ms 500
  done
  kn_spawn "ping-rate" "$(kn_ns a0)" 30 "$KN_BIN/kairos-netping" --client "$(kn_ip 6)" --port 7777 \
    --count 4000 --interval-ms 0.5 --size 1000 --wait-ms 500
  local fail=0 line
  declare -A L
  for h in plain zero imp jit rate; do
    kn_wait "ping-$h" 40 || true
    L[$h]=$(grep '^netping ' "$KN_LOGDIR/ping-$h.log")
    echo "ping $h: ${L[$h]}"
    [ -n "${L[$h]}" ] || { kn_log "no result from ping-$h"; fail=1; }
  done
  [ $fail = 0 ] || exit 1
  local c
  for h in imp jit rate; do
    c=$(kn_relay_stop "$h")
    echo "relay $h counters:"
    echo "$c" | sed 's/^/  /'
  done
  # Delay checks use the minimum RTT: on a loaded host (ctest -j, builds)
  # scheduling adds milliseconds to the median but never removes the delay.
  local base zero imp jit ab ba
  base=$(kv rtt_min_ms "${L[plain]}") zero=$(kv rtt_min_ms "${L[zero]}") imp=$(kv rtt_min_ms "${L[imp]}")
  check() { if fcmp "$2"; then echo "  ok   $1"; else echo "  FAIL $1 ($2)"; fail=1; fi; }
  echo "RTT min / p50: plain bridge $base / $(kv rtt_p50_ms "${L[plain]}") ms," \
    "relay without impairment $zero / $(kv rtt_p50_ms "${L[zero]}") ms," \
    "relay 5 ms + 1 % $imp / $(kv rtt_p50_ms "${L[imp]}") ms"
  echo "RTT added by the 5 ms relay: min $(awk "BEGIN{printf \"%.3f\", $imp - $zero}") ms," \
    "p50 $(awk "BEGIN{printf \"%.3f\", $(kv rtt_p50_ms "${L[imp]}") - $(kv rtt_p50_ms "${L[zero]}")}") ms (configured 2 x 5 = 10 ms)"
  echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
  check "relay 0: adds < 1 ms to the min RTT" "$zero - $base < 1.0"
  check "5 ms relay: min RTT >= 10 ms" "$imp >= 10.0"
  # The lower bound is the absolute one above: the relay's own overhead (in
  # relay-0's min) varies by tenths of a ms between runs, so it is no floor.
  check "5 ms relay: min RTT <= relay-0 min + 11.5 ms" "$imp - $zero <= 11.5"
  ab=$(grep 'exit a->b' "$KN_LOGDIR/relay-imp.log") ba=$(grep 'exit b->a' "$KN_LOGDIR/relay-imp.log")
  local lab lba
  lab=$(awk "BEGIN{printf \"%.3f\", 100 * $(sed -n 's/.*(loss=\([0-9]*\).*/\1/p' <<<"$ab") / $(kv received "$ab")}")
  lba=$(awk "BEGIN{printf \"%.3f\", 100 * $(sed -n 's/.*(loss=\([0-9]*\).*/\1/p' <<<"$ba") / $(kv received "$ba")}")
  echo "5 ms / 1 % relay: frames dropped by the relay: host egress $lab %, host ingress $lba %;" \
    "measured by netping: towards the host $(kv loss_fwd_pct "${L[imp]}") %, from the host $(kv loss_back_pct "${L[imp]}") %," \
    "round trip $(kv loss_rtt_pct "${L[imp]}") % (plain bridge: $(kv loss_rtt_pct "${L[plain]}") %)"
  check "relay loss each way 0.5..1.5 % (1 % configured, ~3000 frames)" "$lab >= 0.5 && $lab <= 1.5 && $lba >= 0.5 && $lba <= 1.5"
  check "netping one-way loss 0.3..3 % each way" \
    "$(kv loss_fwd_pct "${L[imp]}") >= 0.3 && $(kv loss_fwd_pct "${L[imp]}") <= 3.0 && $(kv loss_back_pct "${L[imp]}") >= 0.3 && $(kv loss_back_pct "${L[imp]}") <= 3.0"
  jit=${L[jit]}
  echo "jitter 5 +- 2 ms each way: RTT min $(kv rtt_min_ms "$jit") p50 $(kv rtt_p50_ms "$jit") p99 $(kv rtt_p99_ms "$jit") max $(kv rtt_max_ms "$jit") ms"
  check "jitter: min RTT >= 6 ms (2 x (5 - 2))" "$(kv rtt_min_ms "$jit") >= 6.0"
  check "jitter: min RTT <= relay-0 min + 7 ms" "$(kv rtt_min_ms "$jit") <= $zero + 7.0"
  check "jitter: p99 - min >= 3 ms" "$(kv rtt_p99_ms "$jit") - $(kv rtt_min_ms "$jit") >= 3.0"
  # 4000 x 1000-byte datagrams (1042-byte frames) every 0.5 ms = 16.7 Mbit/s offered towards the host.
  local srx rate send_s
  srx=$(kv server_rx "${L[rate]}") send_s=$(awk "BEGIN{print $(kv send_ms "${L[rate]}") / 1000.0}")
  rate=$(awk "BEGIN{printf \"%.2f\", ($srx * 1042 * 8) / $send_s / 1e6}")
  echo "rate limit 4 Mbit/s towards the host: $srx of 4000 frames got through in $send_s s: $rate Mbit/s;" \
    "from the host (unlimited) loss $(kv loss_back_pct "${L[rate]}") %"
  check "rate limit: 3.0..5.0 Mbit/s delivered" "$rate >= 3.0 && $rate <= 5.0"
  [ $fail = 0 ] || exit 1
  echo "PASS"
}
octet_of() { case $1 in a0) echo 1 ;; plain) echo 2 ;; zero) echo 3 ;; imp) echo 4 ;; jit) echo 5 ;; rate) echo 6 ;; esac; }

# ---------------------------------------------------------------------------
# Probe writer in namespace a0, reader in a1; with `impaired` a relay on a1's
# link adds 5 ms one-way and 1 % loss each way. Reliable keep-all (stream
# QoS), 1000 samples at 1 kHz: once the reliable session is open (--prime: the
# reader has acknowledged a priming sample), the reader must get every sample,
# in order. Without --prime a Cyclone reader may skip samples of a Fast DDS
# writer lost before that writer's first heartbeat (docs/dds.md, "Reliability
# across vendors"; tests/dds/repro/stream-loss.sh).
case_probe() {
  local wv=$1 rv=$2 mode=$3 domain=${4:-7}
  need_bin kairos-dds-probe kairos-netem
  kn_hub_up
  kn_host_add a0 1
  if [ "$mode" = impaired ]; then
    kn_host_add a1 2 --delay 5ms --loss 1% --seed 3
  else
    kn_host_add a1 2
  fi
  local n=1000 t0 t1 rc_r=0 rc_w=0
  t0=$(date +%s.%N)
  kn_spawn reader "$(kn_ns a1)" 60 "$KN_BIN/kairos-dds-probe" --dds "$rv" --domain "$domain" --role reader \
    --type state --qos stream --count $n --expect-all --handshake --prime --timeout-ms 40000
  kn_spawn writer "$(kn_ns a0)" 60 "$KN_BIN/kairos-dds-probe" --dds "$wv" --domain "$domain" --role writer \
    --type state --qos stream --count $n --period-us 1000 --handshake --prime --timeout-ms 40000
  kn_wait reader || rc_r=$?
  t1=$(date +%s.%N)
  kn_wait writer || rc_w=$?
  echo "probe $wv -> $rv ($mode): reader exit $rc_r, writer exit $rc_w," \
    "$(grep -h first_sample_ms "$KN_LOGDIR/reader.log" | head -1)," \
    "all $n samples in $(awk "BEGIN{printf \"%.2f\", $t1 - $t0}") s"
  local relay="" lost_to_reader=0
  if [ "$mode" = impaired ]; then
    relay=$(kn_relay_stop a1)
    echo "$relay" | sed 's/^/  relay: /'
    lost_to_reader=$(sed -n 's/.*exit b->a .*(loss=\([0-9]*\).*/\1/p' <<<"$relay")
  fi
  if [ $rc_r != 0 ] || [ $rc_w != 0 ]; then
    echo "--- reader log"; tail -20 "$KN_LOGDIR/reader.log"; echo "--- writer log"; tail -20 "$KN_LOGDIR/writer.log"
    exit 1
  fi
  # The case is about repair: it proves nothing if no frame towards the reader was lost.
  if [ "$mode" = impaired ] && ! [ "${lost_to_reader:-0}" -gt 0 ]; then
    echo "FAIL: the relay dropped no frame towards the reader (loss=${lost_to_reader:-?}): nothing was repaired"
    exit 1
  fi
  echo "PASS"
}

# ---------------------------------------------------------------------------
# In-process reference run (no DDS, root namespace, no network at all).
inprocess_run() {
  local scenario=$1 out=$2
  shift 2
  if ! timeout -k 3 300 env KAIROS_DIST_RUN="$KN_RUN" "$KN_BIN/kairos" run "$scenario" --inprocess --no-plot --out "$out" "$@" \
      >"$KN_LOGDIR/inprocess-$(basename "$out").log" 2>&1; then
    local rc=$?
    [ $rc = 1 ] || { tail -5 "$KN_LOGDIR/inprocess-$(basename "$out").log"; kn_die "in-process run failed (exit $rc)"; }
  fi
  [ -s "$out/trajectory.csv" ] || kn_die "in-process run wrote no trajectory.csv"
}

# One distributed run of SCENARIO: one `kairos run --only` per namespace.
# dist_run TAG SCENARIO DOMAIN "ns1:share1" "ns2:share2" ... [-- extra kairos run args]
# Shares: sim | planner | agents=A-B | sim,agents=0-1 ...; vendors from V_*.
# Sets RUN_DIR (the sim's run directory) and RUN_WALL (s).
dist_run() {
  local tag=$1 scenario=$2 domain=$3
  shift 3
  local specs=() extra=()
  while [ $# -gt 0 ] && [ "$1" != -- ]; do specs+=("$1"); shift; done
  [ $# -gt 0 ] && shift && extra=("$@")
  local spec host share t0 t1 rc fail=0 names=()
  t0=$(date +%s.%N)
  for spec in "${specs[@]}"; do
    host=${spec%%:*} share=${spec#*:}
    local v=() a lo hi
    # Per-role vendors: sim/planner by --dds-sim/--dds-planner; the agents of a
    # launcher share one vendor (--dds-agents): that of its first agent.
    v+=(--dds-sim "$V_SIM" --dds-planner "$V_PLANNER")
    if [[ $share =~ agents=([0-9]+) ]]; then v+=(--dds-agents "${V_AGENT[${BASH_REMATCH[1]}]}"); fi
    kn_spawn "$tag-$host" "$(kn_ns "$host")" 280 "$KN_BIN/kairos" run "$scenario" --only "$share" --domain "$domain" \
      --no-plot --out "$KN_WORK/$tag/$host" "${v[@]}" "${extra[@]}"
    names+=("$tag-$host")
  done
  for a in "${names[@]}"; do
    rc=0
    kn_wait "$a" || rc=$?
    if [ $rc != 0 ]; then
      kn_log "$a exited $rc"
      tail -5 "$KN_LOGDIR/$a.log" | sed 's/^/    /' >&2
      local lg
      for lg in "$KN_WORK/$tag/${a#"$tag"-}"/logs/*.log; do
        [ -f "$lg" ] && { echo "    --- $lg" >&2; tail -4 "$lg" | sed 's/^/    /' >&2; }
      done
      fail=1
    fi
  done
  t1=$(date +%s.%N)
  RUN_WALL=$(awk "BEGIN{printf \"%.2f\", $t1 - $t0}")
  RUN_DIR="$KN_WORK/$tag/sim"
  return $fail
}

# Prints the per-vehicle e(t_b) and fails when one is above LIMIT [m].
check_arrival() {
  local dir=$1 limit=${2:-0.005} n_expect=$3 m="$1/metrics.json"
  [ -s "$m" ] || { kn_log "no metrics.json in $dir"; return 1; }
  local n bad
  n=$(jq '.vehicles | length' "$m")
  jq -r '.vehicles[] | "  vehicle \(.id): e(t_b) = \(.arrival_error_m * 1000 | . * 1000 | round / 1000) mm, late \(.late_commands // 0), missing \(.missing_commands // 0)"' "$m"
  echo "  wall_s (sim) = $(jq -r '.wall_s // "?"' "$m"), vendor $(jq -r '.dds // .vendor // "?"' "$m"), mode $(jq -r '.mode // "?"' "$m")"
  [ "$n" = "$n_expect" ] || { kn_log "metrics.json has $n vehicles, expected $n_expect"; return 1; }
  bad=$(jq --argjson l "$limit" '[.vehicles[] | select((.arrival_error_m // 1e9) > $l)] | length' "$m")
  [ "$bad" = 0 ] || { kn_log "$bad vehicle(s) with e(t_b) > $limit m"; return 1; }
}

# The four hosts of the catch cases: sim .1, planner .2, a0 .3, a1 .4 on one
# bridge; arguments (kairos-netem impairment) put a relay on the sim's link.
four_hosts() {
  kn_hub_up
  kn_host_add planner 2
  kn_host_add a0 3
  kn_host_add a1 4
  kn_host_add sim 1 "$@"
}

# RUN_DIR's trajectory.csv against the in-process run's, byte for byte.
check_identical() {
  if cmp -s "$RUN_DIR/trajectory.csv" "$KN_WORK/inprocess/trajectory.csv"; then
    echo "  trajectory.csv byte-identical to the in-process run ($(wc -l <"$RUN_DIR/trajectory.csv") lines)"
  else
    echo "  FAIL trajectory.csv differs from the in-process run: $(cmp "$RUN_DIR/trajectory.csv" "$KN_WORK/inprocess/trajectory.csv" 2>&1 | head -1)"
    return 1
  fi
}

# The 2-agent catch cases' setup for VENDORS spec $1 and scenario $2: the binaries,
# the roles' vendors, the in-process reference run and the 4 hosts.
catch_setup() {
  need_bin kairos kairos-sim kairos-planner kairos-agent
  vendors "$1" 2
  inprocess_run "$2" "$KN_WORK/inprocess"
  four_hosts
}

# ---------------------------------------------------------------------------
case_catch() {
  local spec=$1 domain=${2:-21}
  local scenario="$KN_SRC/scenarios/catch.yaml" fail=0
  catch_setup "$spec" "$scenario"
  dist_run run "$scenario" "$domain" sim:sim planner:planner a0:agents=0 a1:agents=1 || fail=1
  echo "catch over 4 namespaces, $spec (sim $V_SIM, planner $V_PLANNER, agents ${V_AGENT[*]}): wall $RUN_WALL s"
  check_arrival "$RUN_DIR" 0.005 2 || fail=1
  check_identical || fail=1
  [ $fail = 0 ] || exit 1
  echo "PASS"
}

# The catch over the same 4 namespaces with static discovery (kairos run
# --discovery peers): every launcher gets every host's address, nothing is
# multicast; the trajectory is the in-process run's, byte for byte.
case_catch_peers() {
  local spec=$1 domain=${2:-22}
  local scenario="$KN_SRC/scenarios/catch.yaml" fail=0
  catch_setup "$spec" "$scenario"
  dist_run run "$scenario" "$domain" sim:sim planner:planner a0:agents=0 a1:agents=1 \
    -- --discovery peers --peers 10.231.7.1,10.231.7.2,10.231.7.3,10.231.7.4 || fail=1
  echo "catch over 4 namespaces, peers discovery, $spec (sim $V_SIM, planner $V_PLANNER, agents ${V_AGENT[*]}): wall $RUN_WALL s"
  grep -h "peers discovery" "$KN_LOGDIR"/run-*.log | head -1 | sed 's/^/  /'
  [ "$(grep -l "peers discovery (--discovery peers)" "$KN_LOGDIR"/run-*.log | wc -l)" = 4 ] ||
    { kn_log "not every launcher chose peers discovery"; fail=1; }
  check_arrival "$RUN_DIR" 0.005 2 || fail=1
  check_identical || fail=1
  [ $fail = 0 ] || exit 1
  echo "PASS"
}

# ---------------------------------------------------------------------------
# catch-short.yaml twice over 4 namespaces: plain, then with the sim's link
# through kairos-netem at 5 ms one-way delay and 1 % loss in each direction
# (every state and command crosses it). Both must reproduce the in-process
# trajectory byte for byte; only the wall time changes.
case_lockstep_impaired() {
  local spec=$1 domain=${2:-31}
  need_bin kairos kairos-sim kairos-planner kairos-agent kairos-netem
  vendors "$spec" 2
  local scenario="$HERE/catch-short.yaml"
  inprocess_run "$scenario" "$KN_WORK/inprocess"
  four_hosts --delay 5ms --loss 1% --seed 11
  local fail=0 wall_imp
  dist_run imp "$scenario" "$domain" sim:sim planner:planner a0:agents=0 a1:agents=1 || fail=1
  wall_imp=$RUN_WALL
  echo "catch-short, sim link 5 ms one-way + 1 % loss, $spec (sim $V_SIM, planner $V_PLANNER, agents ${V_AGENT[*]}): wall $wall_imp s"
  check_arrival "$RUN_DIR" 0.005 2 || fail=1
  check_identical || fail=1
  kn_relay_stop sim | sed 's/^/  relay sim: /'
  [ $fail = 0 ] || exit 1
  echo "PASS"
}

# Same scenario without the relay: the wall-time reference.
case_lockstep_plain() {
  local spec=$1 domain=${2:-41}
  local scenario="$HERE/catch-short.yaml" fail=0
  catch_setup "$spec" "$scenario"
  dist_run plain "$scenario" "$domain" sim:sim planner:planner a0:agents=0 a1:agents=1 || fail=1
  echo "catch-short, no impairment, $spec: wall $RUN_WALL s"
  check_arrival "$RUN_DIR" 0.005 2 || fail=1
  check_identical || fail=1
  [ $fail = 0 ] || exit 1
  echo "PASS"
}

# ---------------------------------------------------------------------------
# 8 agents spread over the 4 namespaces: sim + agents 0-1 | planner + agents
# 2-3 | agents 4-5 | agents 6-7.
case_n8() {
  local spec=$1 domain=${2:-51}
  need_bin kairos kairos-sim kairos-planner kairos-agent
  vendors "$spec" 8
  local scenario="$KN_SRC/scenarios/catch.yaml"
  four_hosts
  local fail=0
  dist_run n8 "$scenario" "$domain" sim:sim,agents=0-1 planner:planner,agents=2-3 a0:agents=4-5 a1:agents=6-7 \
    -- --agents 8 || fail=1
  echo "catch, N = 8 agents over 4 namespaces, $spec: wall $RUN_WALL s"
  check_arrival "$RUN_DIR" 0.005 8 || fail=1
  [ $fail = 0 ] || exit 1
  echo "PASS"
}

# ---------------------------------------------------------------------------
# Two "machines" on different subnets (10.231.7.0/25 and 10.231.7.128/25)
# joined by a router namespace: no multicast crosses, so DDS discovery needs
# peer lists -- exactly what the README's multi-machine section prescribes.
#   1. probe across the router without peers: no match (timeout, exit 4)
#   2. with peers: cyclone->cyclone, fastdds->fastdds, cyclone->fastdds, fastdds->cyclone
#   (3. the two-machine procedure with `kairos run`: case subnets-run)
cyclone_peers_uri() {  # PEER_IP...
  local p peers=""
  for p in "$@"; do peers+="<Peer address=\"$p\"/>"; done
  echo "<CycloneDDS><Domain Id=\"any\"><General><AllowMulticast>spdp</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>30</MaxAutoParticipantIndex><Peers>$peers</Peers><SPDPInterval>1s</SPDPInterval></Discovery></Domain></CycloneDDS>"
}
fastdds_peers_xml() {  # FILE PEER_IP...
  local f=$1 p
  shift
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo '<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">'
    echo '  <participant profile_name="kairos_peers" is_default_profile="true">'
    echo '    <rtps><builtin><initialPeersList>'
    for p in "$@"; do echo "      <locator><udpv4><address>$p</address></udpv4></locator>"; done
    echo '    </initialPeersList></builtin></rtps>'
    echo '  </participant>'
    echo '</profiles>'
  } >"$f"
}
# Hosts A (10.231.7.1/25) and B (.129/25) behind router rt; sets the peer
# configuration files and env_for HOST VENDOR.
subnet_hosts() {
  kn_hub_up
  kn_bridge_add br1
  kn_router_add rt 126 254 25
  KN_PLEN=25 KN_GW=$(kn_ip 126) KN_BRIDGE=br0 kn_host_add hosta 1
  KN_PLEN=25 KN_GW=$(kn_ip 254) KN_BRIDGE=br1 kn_host_add hostb 129
  a=$(kn_ip 1) b=$(kn_ip 129)  # globals: env_for and the callers use them
  uri_a=$(cyclone_peers_uri "$b") uri_b=$(cyclone_peers_uri "$a")
  # Fast DDS: own host (localhost, other participants of this machine) + the remote machine.
  fastdds_peers_xml "$KN_WORK/fastdds-hosta.xml" 127.0.0.1 "$b"
  fastdds_peers_xml "$KN_WORK/fastdds-hostb.xml" 127.0.0.1 "$a"
  env_for() {  # HOST VENDOR: env assignments for that host
    case $1-$2 in
      hosta-cyclone) echo "CYCLONEDDS_URI=$uri_a" ;;
      hostb-cyclone) echo "CYCLONEDDS_URI=$uri_b" ;;
      hosta-fastdds) echo "FASTRTPS_DEFAULT_PROFILES_FILE=$KN_WORK/fastdds-hosta.xml" ;;
      hostb-fastdds) echo "FASTRTPS_DEFAULT_PROFILES_FILE=$KN_WORK/fastdds-hostb.xml" ;;
    esac
  }
}
case_subnets() {
  local domain=${1:-61}
  need_bin kairos-dds-probe kairos kairos-sim kairos-planner kairos-agent
  subnet_hosts
  local fail=0 rc
  probe_pair() {  # TAG WRITER_VENDOR READER_VENDOR PEERS(0|1) TIMEOUT_MS
    local tag=$1 wv=$2 rv=$3 peers=$4 t=$5 ew=() er=() rc_r=0 rc_w=0
    if [ "$peers" = 1 ]; then ew=("$(env_for hosta "$wv")") er=("$(env_for hostb "$rv")"); fi
    if [ "$peers" = env ]; then ew=("KAIROS_FASTDDS_PEERS=$b") er=("KAIROS_FASTDDS_PEERS=$a"); fi
    kn_spawn "$tag-r" "$(kn_ns hostb)" 40 env "${er[@]}" "$KN_BIN/kairos-dds-probe" --dds "$rv" --domain "$domain" \
      --role reader --type plan --count 20 --timeout-ms "$t"
    kn_spawn "$tag-w" "$(kn_ns hosta)" 40 env "${ew[@]}" "$KN_BIN/kairos-dds-probe" --dds "$wv" --domain "$domain" \
      --role writer --type plan --count 20 --timeout-ms "$t"
    kn_wait "$tag-r" || rc_r=$?
    kn_wait "$tag-w" || rc_w=$?
    echo "$rc_r $rc_w"
  }
  rc=$(probe_pair nopeers cyclone cyclone 0 4000)
  echo "subnets, no peers, cyclone->cyclone: reader/writer exit $rc (expected 4 4: no discovery across the router)"
  [ "$rc" = "4 4" ] || fail=1
  local w r
  for w in cyclone fastdds; do
    for r in cyclone fastdds; do
      rc=$(probe_pair "peers-$w-$r" "$w" "$r" 1 20000)
      echo "subnets, with peers, $w->$r: reader/writer exit $rc, $(grep -h first_sample_ms "$KN_LOGDIR/peers-$w-$r-r.log" | head -1)"
      [ "$rc" = "0 0" ] || { fail=1; tail -3 "$KN_LOGDIR/peers-$w-$r-r.log" "$KN_LOGDIR/peers-$w-$r-w.log"; }
    done
  done
  rc=$(probe_pair peers-env fastdds fastdds env 20000)
  echo "subnets, KAIROS_FASTDDS_PEERS, fastdds->fastdds: reader/writer exit $rc, $(grep -h first_sample_ms "$KN_LOGDIR/peers-env-r.log" | head -1)"
  [ "$rc" = "0 0" ] || fail=1
  # The full two-host `kairos run --only` procedure: case subnets-run.
  [ $fail = 0 ] || exit 1
  echo "PASS"
}

# The two-machine procedure of the README across the router of case_subnets:
# `kairos run --only sim,planner` on host A, `--only agents=0-1` on host B,
# same --domain, discovery by peer lists only.
#   subnets-run VENDOR DOMAIN
case_subnets_run() {
  local v=$1 domain=${2:-62}
  need_bin kairos kairos-sim kairos-planner kairos-agent
  subnet_hosts
  local scenario="$KN_SRC/scenarios/catch.yaml" rc_a=0 rc_b=0
  local ea eb
  ea=$(env_for hosta "$v") eb=$(env_for hostb "$v")
  kn_spawn two-a "$(kn_ns hosta)" 200 env "$ea" "$KN_BIN/kairos" run "$scenario" --only sim,planner --domain "$domain" \
    --dds "$v" --no-plot --out "$KN_WORK/two/hosta"
  kn_spawn two-b "$(kn_ns hostb)" 200 env "$eb" "$KN_BIN/kairos" run "$scenario" --only agents=0-1 --domain "$domain" \
    --dds "$v" --no-plot --out "$KN_WORK/two/hostb"
  kn_wait two-a || rc_a=$?
  kn_wait two-b || rc_b=$?
  echo "two hosts on two subnets, $v, peer lists: host A (sim, planner) exit $rc_a, host B (agents 0-1) exit $rc_b"
  local fail=0
  if [ $rc_a != 0 ] || [ $rc_b != 0 ]; then
    fail=1
    local lg
    for lg in "$KN_LOGDIR"/two-*.log "$KN_WORK"/two/*/logs/*.log; do
      [ -f "$lg" ] && { echo "--- $lg"; tail -5 "$lg"; }
    done
  fi
  check_arrival "$KN_WORK/two/hosta" 0.005 2 || fail=1
  [ $fail = 0 ] || exit 1
  echo "PASS"
}

# ---------------------------------------------------------------------------
# One point of the latency-tolerance study (kairos-bench network): the catch in
# real time over 4 namespaces (sim | planner | agent 0 | agent 1), the sim's
# link through kairos-netem with DELAY_MS one-way and LOSS_PCT loss in each
# direction, so every state reaches each agent DELAY_MS late and every command
# reaches the sim DELAY_MS late (the loop delay is 2 x DELAY_MS on top of the
# 1 ms step). The flight's own criteria may fail (that is the measurement):
# exit 0 whenever the sim wrote metrics.json, printed as `netpoint: run_dir=DIR`.
#   netpoint VENDORS DELAY_MS LOSS_PCT SEED [SCENARIO [JITTER_MS [RUN_ARGS...]]]
case_netpoint() {
  local spec=$1 delay=$2 loss=$3 seed=$4 scenario=${5:-$KN_SRC/scenarios/catch.yaml} jitter=${6:-0}
  if [ $# -gt 6 ]; then shift 6; else shift $#; fi
  need_bin kairos kairos-sim kairos-planner kairos-agent kairos-netem
  vendors "$spec" 2
  four_hosts --delay "${delay}ms" --jitter "${jitter}ms" --loss "${loss}%" --seed "$seed"
  dist_run rt "$scenario" 7 sim:sim planner:planner a0:agents=0 a1:agents=1 -- --mode realtime "$@" || true
  echo "netpoint $spec delay ${delay} ms jitter ${jitter} ms loss ${loss} %: wall $RUN_WALL s"
  kn_relay_stop sim | sed 's/^/  relay sim: /'
  [ -s "$RUN_DIR/metrics.json" ] || kn_die "the sim wrote no metrics.json (logs in $KN_WORK)"
  echo "netpoint: run_dir=$RUN_DIR"
}

# ---------------------------------------------------------------------------
# A multi-host run recorded on the agents' host: sim and planner in namespaces
# of their own, both agents in a third whose launcher runs with --record, so
# kairos-record sees the sim's states and the planner's plan only across the
# bridge. run.mcap there must hold as many states per vehicle as the sim says
# it published, commands and every plan (tests/record/counts.mjs), and decode
# to the sim's trajectory.csv (tests/record/validate.mjs).
#   record VENDOR DOMAIN
case_record() {
  local v=$1 domain=${2:-71}
  need_bin kairos kairos-sim kairos-planner kairos-agent kairos-record
  local node
  node=$(command -v node) || kn_skip "node not installed (scripts/setup-deps.sh)"
  vendors "$v" 2
  kn_hub_up
  kn_host_add sim 1
  kn_host_add planner 2
  kn_host_add agents 3
  local scenario="$HERE/catch-short.yaml" rc_s=0 rc_p=0 rc_a=0 fail=0
  # The agents' launcher first: its recorder's readers exist before the sim writes.
  kn_spawn rec-agents "$(kn_ns agents)" 200 "$KN_BIN/kairos" run "$scenario" --only agents=0-1 --record --domain "$domain" \
    --dds "$v" --no-plot --out "$KN_WORK/rec/agents"
  kn_spawn rec-sim "$(kn_ns sim)" 200 "$KN_BIN/kairos" run "$scenario" --only sim --domain "$domain" \
    --dds "$v" --no-plot --out "$KN_WORK/rec/sim"
  kn_spawn rec-planner "$(kn_ns planner)" 200 "$KN_BIN/kairos" run "$scenario" --only planner --domain "$domain" \
    --dds "$v" --no-plot --out "$KN_WORK/rec/planner"
  kn_wait rec-sim || rc_s=$?
  kn_wait rec-planner || rc_p=$?
  kn_wait rec-agents || rc_a=$?
  echo "recorded multi-host run, $v: sim exit $rc_s, planner exit $rc_p, agents (recording) exit $rc_a"
  if [ $rc_s != 0 ] || [ $rc_p != 0 ] || [ $rc_a != 0 ]; then
    fail=1
    local lg
    for lg in "$KN_LOGDIR"/rec-*.log "$KN_WORK"/rec/*/logs/*.log; do
      [ -f "$lg" ] && { echo "--- $lg"; tail -5 "$lg"; }
    done
  fi
  local mcap="$KN_WORK/rec/agents/run.mcap"
  "$node" "$KN_SRC/tests/record/counts.mjs" "$KN_WORK/rec/sim" --mcap "$mcap" --vehicles 2 || fail=1
  "$node" "$KN_SRC/tests/record/validate.mjs" "$mcap" --csv "$KN_WORK/rec/sim/trajectory.csv" || fail=1
  [ $fail = 0 ] || exit 1
  echo "PASS"
}

# ---------------------------------------------------------------------------
case_check_clean() {
  local fail=0 ns p
  # Give the previous test's trap a moment (ctest starts us right after it).
  sleep 0.5
  ns=$(ip netns list 2>/dev/null | awk '{print $1}' | grep -E '^kairos-[0-9]+-' || true)
  if [ -n "$ns" ]; then
    echo "FAIL: namespaces left: $(echo $ns)"
    fail=1
  fi
  local relays
  relays=$(pgrep -x kairos-netem || true)  # anyone's relay: only this harness starts them
  if [ -n "$relays" ]; then
    echo "FAIL: kairos-netem relays running: $relays"
    fail=1
  fi
  # Any process of this build (sim, planner, agents, launcher, probe, relay,
  # netping) in a network namespace other than ours: a leftover of the harness.
  local me x exe
  me=$(readlink /proc/$$/ns/net)
  for x in /proc/[0-9]*; do
    exe=$(readlink "$x/exe" 2>/dev/null) || continue
    case $exe in "$(readlink -f "$KN_BIN")"/kairos*) ;; *) continue ;; esac
    if [ "$(readlink "$x/ns/net" 2>/dev/null)" != "$me" ]; then
      echo "FAIL: $exe (pid ${x#/proc/}) still running in another network namespace"
      fail=1
    fi
  done
  if [ $fail != 0 ]; then
    kn_stale_cleanup  # leave the host clean anyway
    exit 1
  fi
  echo "PASS: no kairos namespaces, relays or processes left"
}

# ---------------------------------------------------------------------------
case $CASE in
  check-clean)
    [ "$(id -u)" = 0 ] || kn_skip "needs root (network namespaces)"
    case_check_clean ;;
  setup)
    [ "$(id -u)" = 0 ] || kn_skip "needs root (network namespaces)"
    case_setup ;;
  ping | probe | catch | catch-peers | lockstep-impaired | lockstep-plain | n8 | subnets | subnets-run | netpoint | record)
    kn_require
    kn_install_traps
    kn_stale_cleanup
    "case_${CASE//-/_}" "$@" ;;
  *) echo "unknown case '$CASE'" >&2; exit 2 ;;
esac
