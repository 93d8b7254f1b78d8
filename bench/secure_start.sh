#!/bin/bash
# bench/secure_start.sh N DOMAIN [OPTIONS]: start N secure Fast DDS participants
# at once with the vendor alone (kairos-bench-secure-start-fastdds: no topic, no
# kairos code) and print, per participant, the time until it had authenticated
# and discovered all N-1 others, or TIMEOUT with its counts. OPTIONS go to every
# participant (--unicast-only, --lease-ms, --timeout-ms, --events, ...; see the
# header of bench/raw/secure_start_fastdds.cpp). The identities (sim, planner,
# agent-0..N-3) come from `kairos security init` in $PKI (made when missing).
# Exit 0 when every participant finished, 1 when some timed out.
set -u
N=${1:?usage: secure_start.sh N DOMAIN [OPTIONS]}; D=${2:?usage: secure_start.sh N DOMAIN [OPTIONS]}; shift 2
BIN=${BIN:-$(dirname "$0")/../build/bin}
OUT=${OUT:-$(mktemp -d /tmp/secure-start.XXXXXX)}
PKI=${PKI:-$OUT/pki}
mkdir -p "$OUT" || exit 3
[ -d "$PKI" ] || "$BIN/kairos" security init "$PKI" --agents $((N > 2 ? N - 2 : 1)) > /dev/null || exit 3
ids=(sim planner); for ((i = 0; i < N - 2; i++)); do ids+=("agent-$i"); done
pids=()
for id in "${ids[@]:0:$N}"; do
  "$BIN/kairos-bench-secure-start-fastdds" --dir "$PKI" --identity "$id" --domain "$D" --peers "$N" "$@" \
    > "$OUT/$id.log" 2>&1 &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; done
grep -h "^secure-start" "$OUT"/*.log | grep -v " end "
echo "logs in $OUT"
done=$(grep -h "^secure-start" "$OUT"/*.log | grep -v " end " | grep -vc TIMEOUT)
[ "$done" -eq "$N" ]
