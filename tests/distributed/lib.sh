# kairos network-namespace harness (sourced by run.sh and bench/scale_netns.sh).
#
# Topology (nothing in the root namespace but the processes' parents):
#
#   <run>-hub:  br0 (bridge) ── p-<h> ── ...            one port per host
#   <run>-<h>:  lo, eth0 = 10.231.7.<n>/24
#     plain host:     eth0 ══veth══ p-<h> (on br0)
#     impaired host:  eth0 ══veth══ ra-<h> [kairos-netem in hub] rb-<h> ══veth══ p-<h> (on br0)
#
# <run> is kairos-<pid of the test script>: a namespace whose pid is dead is
# stale (crashed earlier run) and is removed by kn_stale_cleanup.
# Every child runs as `ip netns exec NS env KAIROS_DIST_RUN=<run> timeout ...`
# (a process cannot leave its network namespace), and kn_cleanup (trap EXIT,
# also on INT/TERM) stops them, kills whatever is left in our namespaces
# (`ip netns pids`) and deletes the namespaces. (No scan of /proc/*/environ:
# reading another process's environ takes its mm lock and can block for
# seconds on a busy host.)

KN_SUBNET=${KN_SUBNET:-10.231.7}
KN_RUN=${KN_RUN:-kairos-$$}
KN_HUB="$KN_RUN-hub"
KN_NS=()              # namespaces we created, in order
declare -A KN_PID=()  # child name -> pid
KN_CLEANED=0

kn_log() { printf '[%s] %s\n' "$(date +%T.%3N)" "$*" >&2; }
kn_die() { kn_log "FAIL: $*"; exit 1; }
kn_skip() { echo "SKIP: $*"; exit 77; }

# kn_args USAGE CODE ARGS...: a script's leading --bin DIR and --src DIR into
# KN_BIN and KN_SRC, the arguments after them into KN_ARGS; without both,
# prints "usage: USAGE" and exits CODE.
kn_args() {
  local usage=$1 code=$2
  shift 2
  KN_BIN="" KN_SRC=""
  while [ $# -gt 1 ]; do
    case $1 in
      --bin) KN_BIN=$2; shift 2 ;;
      --src) KN_SRC=$2; shift 2 ;;
      *) break ;;
    esac
  done
  [ -n "$KN_BIN" ] && [ -n "$KN_SRC" ] || { echo "usage: $usage" >&2; exit "$code"; }
  KN_ARGS=("$@")
}

# kn_workdir DIR: DIR, emptied, as KN_WORK, with the children's logs in
# KN_LOGDIR = DIR/logs.
kn_workdir() {
  KN_WORK=$1
  rm -rf "$KN_WORK"
  mkdir -p "$KN_WORK"
  KN_LOGDIR="$KN_WORK/logs"
  mkdir -p "$KN_LOGDIR"
}

# Skips (exit 77, one line) without root, ip netns, veth, bridge or a tool.
kn_require() {
  [ "$(id -u)" = 0 ] || kn_skip "needs root (network namespaces); run as root or skip label distributed"
  command -v ip >/dev/null || kn_skip "iproute2 'ip' not found"
  command -v timeout >/dev/null || kn_skip "coreutils 'timeout' not found"
  command -v jq >/dev/null || kn_skip "'jq' not found (reads metrics.json)"
  local t="$KN_RUN-chk" err
  if ! err=$(ip netns add "$t" 2>&1); then kn_skip "ip netns add not permitted: ${err%%$'\n'*}"; fi
  if ! err=$(ip -n "$t" link add kchk0 type veth peer name kchk1 2>&1); then
    ip netns del "$t" 2>/dev/null; kn_skip "veth not available: ${err%%$'\n'*}"
  fi
  if ! err=$(ip -n "$t" link add kchkbr type bridge 2>&1); then
    ip netns del "$t" 2>/dev/null; kn_skip "bridge not available: ${err%%$'\n'*}"
  fi
  ip netns del "$t"
}

# Kills every process inside namespace $1 (they are all ours).
kn_kill_ns_pids() {
  local pids
  pids=$(ip netns pids "$1" 2>/dev/null) || return 0
  [ -n "$pids" ] && kill -KILL $pids 2>/dev/null
  return 0
}

# Removes namespaces (and their processes) of earlier runs whose script died.
kn_stale_cleanup() {
  local ns owner n=0
  for ns in $(ip netns list 2>/dev/null | awk '{print $1}' | grep -E '^kairos-[0-9]+-'); do
    owner=${ns#kairos-}; owner=${owner%%-*}
    if [ "$owner" != "$$" ] && ! kill -0 "$owner" 2>/dev/null; then
      kn_kill_ns_pids "$ns"
      ip netns del "$ns" 2>/dev/null && n=$((n + 1))
    fi
  done
  [ "$n" -gt 0 ] && kn_log "removed $n stale namespace(s) of crashed runs"
  return 0
}

kn_cleanup() {
  [ "$KN_CLEANED" = 1 ] && return 0
  KN_CLEANED=1
  local name pid i
  # Relays last: a process stopping cleanly may still need the network.
  for name in "${!KN_PID[@]}"; do
    [[ $name == relay-* ]] || kill -TERM "${KN_PID[$name]}" 2>/dev/null
  done
  for i in $(seq 30); do
    local alive=0
    for name in "${!KN_PID[@]}"; do
      [[ $name == relay-* ]] && continue
      kill -0 "${KN_PID[$name]}" 2>/dev/null && alive=1
    done
    [ $alive = 0 ] && break
    sleep 0.1
  done
  for name in "${!KN_PID[@]}"; do
    [[ $name == relay-* ]] && kill -TERM "${KN_PID[$name]}" 2>/dev/null
  done
  sleep 0.2
  for name in "${!KN_PID[@]}"; do kill -KILL "${KN_PID[$name]}" 2>/dev/null; done
  for ((i = ${#KN_NS[@]} - 1; i >= 0; i--)); do
    kn_kill_ns_pids "${KN_NS[$i]}"
    ip netns del "${KN_NS[$i]}" 2>/dev/null
  done
  wait 2>/dev/null
  return 0
}

kn_install_traps() {
  trap 'kn_cleanup' EXIT
  trap 'kn_log "interrupted"; exit 130' INT
  trap 'kn_log "terminated"; exit 143' TERM
}

kn_ns_add() {
  ip netns add "$1" || kn_die "ip netns add $1"
  KN_NS+=("$1")
  ip -n "$1" link set lo up
  # IPv4 only: no IPv6 autoconfiguration chatter through the relays.
  ip netns exec "$1" sysctl -qw net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1 >/dev/null 2>&1
  return 0
}

kn_hub_up() {
  kn_ns_add "$KN_HUB"
  ip -n "$KN_HUB" link add br0 type bridge || kn_die "bridge in $KN_HUB"
  # No IGMP snooping: DDS multicast (SPDP 239.255.0.1) is flooded to every port.
  ip -n "$KN_HUB" link set br0 type bridge mcast_snooping 0 stp_state 0 forward_delay 0 2>/dev/null
  ip -n "$KN_HUB" link set br0 up
}

# kn_bridge_add NAME: one more bridge in the hub (a second subnet).
kn_bridge_add() {
  ip -n "$KN_HUB" link add "$1" type bridge || kn_die "bridge $1"
  ip -n "$KN_HUB" link set "$1" type bridge mcast_snooping 0 stp_state 0 forward_delay 0 2>/dev/null
  ip -n "$KN_HUB" link set "$1" up
}

# kn_router_add NAME OCTET_ON_BR0 OCTET_ON_BR1 PLEN: IPv4 router between br0
# and br1 (no multicast routing: SPDP multicast stays in its subnet).
kn_router_add() {
  local ns="$KN_RUN-$1"
  kn_ns_add "$ns"
  ip link add eth0 netns "$ns" type veth peer name "p-$1-0" netns "$KN_HUB" || kn_die "router veth 0"
  ip link add eth1 netns "$ns" type veth peer name "p-$1-1" netns "$KN_HUB" || kn_die "router veth 1"
  ip -n "$KN_HUB" link set "p-$1-0" master br0 up
  ip -n "$KN_HUB" link set "p-$1-1" master br1 up
  ip -n "$ns" addr add "$KN_SUBNET.$2/$4" dev eth0
  ip -n "$ns" addr add "$KN_SUBNET.$3/$4" dev eth1
  ip -n "$ns" link set eth0 up
  ip -n "$ns" link set eth1 up
  ip netns exec "$ns" sysctl -qw net.ipv4.ip_forward=1 >/dev/null
}

# kn_spawn NAME NS TIMEOUT_S CMD...: background child, output in $KN_LOGDIR/NAME.log.
kn_spawn() {
  local name=$1 ns=$2 t=$3
  shift 3
  ip netns exec "$ns" env KAIROS_DIST_RUN="$KN_RUN" timeout -k 3 "$t" "$@" >"$KN_LOGDIR/$name.log" 2>&1 &
  KN_PID[$name]=$!
}

# kn_wait NAME [MAX_S]: exit code of child NAME (killed after MAX_S, default: its own timeout).
kn_wait() {
  local name=$1 pid=${KN_PID[$1]} rc=0
  if [ -n "${2:-}" ]; then
    local end=$((SECONDS + $2))
    while kill -0 "$pid" 2>/dev/null && [ $SECONDS -lt $end ]; do sleep 0.1; done
    kill -0 "$pid" 2>/dev/null && { kn_log "$name still running after $2 s: killed"; kill -TERM "$pid"; }
  fi
  wait "$pid" || rc=$?
  return $rc
}

# kn_wait_line NAME REGEX MAX_S: waits until NAME's log matches.
kn_wait_line() {
  local end=$((SECONDS + $3))
  while [ $SECONDS -lt $end ]; do
    grep -qE "$2" "$KN_LOGDIR/$1.log" 2>/dev/null && return 0
    kill -0 "${KN_PID[$1]}" 2>/dev/null || { grep -qE "$2" "$KN_LOGDIR/$1.log" 2>/dev/null; return; }
    sleep 0.05
  done
  return 1
}

# kn_host_add NAME OCTET [kairos-netem impairment args...]
# With impairment args a relay sits between the host and the bridge:
# its side a is the host (a->b = the host's egress), side b the bridge.
# Environment: KN_BRIDGE (default br0), KN_PLEN (prefix length, default 24),
# KN_GW (default route via this address, default none).
kn_host_add() {
  local name=$1 octet=$2
  shift 2
  local ns="$KN_RUN-$name" br=${KN_BRIDGE:-br0} plen=${KN_PLEN:-24}
  kn_ns_add "$ns"
  if [ $# -eq 0 ]; then
    ip link add eth0 netns "$ns" type veth peer name "p-$name" netns "$KN_HUB" || kn_die "veth for $name"
  else
    ip link add eth0 netns "$ns" type veth peer name "ra-$name" netns "$KN_HUB" || kn_die "veth a for $name"
    ip link add "rb-$name" netns "$KN_HUB" type veth peer name "p-$name" netns "$KN_HUB" || kn_die "veth b for $name"
    ip -n "$KN_HUB" link set "ra-$name" up
    ip -n "$KN_HUB" link set "rb-$name" up
  fi
  ip -n "$KN_HUB" link set "p-$name" master "$br"
  ip -n "$KN_HUB" link set "p-$name" up
  ip -n "$ns" addr add "$KN_SUBNET.$octet/$plen" dev eth0
  ip -n "$ns" link set eth0 up
  ip -n "$ns" route add 224.0.0.0/4 dev eth0
  if [ -n "${KN_GW:-}" ]; then ip -n "$ns" route add default via "$KN_GW" dev eth0; fi
  if [ $# -gt 0 ]; then
    # Real-time priority: the relay stands for a wire, which the CPU load of
    # the processes under test must not stall (falls back to normal if refused).
    kn_spawn "relay-$name" "$KN_HUB" 3600 "$KN_BIN/kairos-netem" -a "ra-$name" -b "rb-$name" \
      --rt-priority "${KN_RELAY_RT:-20}" "$@"
    kn_wait_line "relay-$name" 'READY' 5 || { cat "$KN_LOGDIR/relay-$name.log" >&2; kn_die "relay for $name did not start"; }
  fi
  return 0
}

kn_ns() { echo "$KN_RUN-$1"; }
kn_ip() { echo "$KN_SUBNET.$1"; }

# Stops relay NAME (SIGTERM) and prints its exit counters.
kn_relay_stop() {
  local n="relay-$1"
  kill -TERM "${KN_PID[$n]}" 2>/dev/null
  kn_wait "$n" 5 >/dev/null 2>&1
  unset "KN_PID[$n]"
  grep 'exit' "$KN_LOGDIR/$n.log"
}

# kn_relay_stats NAME: current counters (SIGUSR1) on stdout.
kn_relay_stats() {
  local n="relay-$1" before
  before=$(grep -c 'stats' "$KN_LOGDIR/$n.log")
  # SIGUSR1 to kairos-netem itself (the pid we hold is `timeout`'s).
  local p
  for p in $(ip netns pids "$KN_HUB"); do
    if [ "$(readlink "/proc/$p/exe")" = "$(readlink -f "$KN_BIN/kairos-netem")" ] &&
       tr '\0' ' ' < "/proc/$p/cmdline" | grep -q -- "-a ra-$1 "; then kill -USR1 "$p"; fi
  done
  local i
  for i in $(seq 20); do
    [ "$(grep -c 'stats' "$KN_LOGDIR/$n.log")" -gt "$before" ] && break
    sleep 0.05
  done
  grep 'stats' "$KN_LOGDIR/$n.log" | tail -2
}

# kv KEY LINE: value of key=value in LINE.
kv() { sed -n "s/.*[ ]$1=\([^ ]*\).*/\1/p" <<<" $2" | head -1; }
# fcmp "EXPR": awk float comparison, exit 0 when true.
fcmp() { awk "BEGIN { exit !($1) }"; }
