#!/usr/bin/env bash
# Reliable keep-all stream across two network namespaces and a lossy relay,
# repeated N times: reports how often the reader saw a gap in the stream.
#
#   stream-loss.sh --bin BUILD/bin [options]
#     --runs N          repetitions (default 20)
#     --writer V        writer vendor cyclone|fastdds (default fastdds)
#     --reader V        reader vendor (default cyclone)
#     --delay D         relay one-way delay (default 5ms)
#     --loss L          relay loss each way (default 1%)
#     --seed S          first relay seed; run i uses S+i-1 (default 3; the
#                       relay's loss pattern per frame ordinal is fixed by it)
#     --same-seed       every run uses --seed S
#     --count N         samples (default 1000), --period-us P (default 1000)
#     --capture         tcpdump the reader's link on both sides of the relay
#     --trace           Cyclone trace (CYCLONEDDS_URI) and Fast DDS info log
#     --out DIR         keep logs of failed runs here (default /tmp/kairos-repro)
#     --extra "ARGS"    extra arguments for both probes
#
# Needs root (network namespaces). Every run builds and removes its own
# namespaces (tests/distributed/lib.sh); nothing is left behind.
# Exit: 0 no run failed, 1 some run failed, 2 setup error, 3 usage.
set -u -o pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
BIN="" RUNS=20 WV=fastdds RV=cyclone DELAY=5ms LOSS=1% SEED=3 SAME=0 COUNT=1000 PERIOD=1000
CAPTURE=0 TRACE=0 OUT=/tmp/kairos-repro EXTRA="" ONE=0 DOMAIN=${KAIROS_REPRO_DOMAIN:-229}
while [ $# -gt 0 ]; do
  case $1 in
    --bin) BIN=$2; shift 2 ;;
    --runs) RUNS=$2; shift 2 ;;
    --writer) WV=$2; shift 2 ;;
    --reader) RV=$2; shift 2 ;;
    --delay) DELAY=$2; shift 2 ;;
    --loss) LOSS=$2; shift 2 ;;
    --seed) SEED=$2; shift 2 ;;
    --same-seed) SAME=1; shift ;;
    --count) COUNT=$2; shift 2 ;;
    --period-us) PERIOD=$2; shift 2 ;;
    --capture) CAPTURE=1; shift ;;
    --trace) TRACE=1; shift ;;
    --out) OUT=$2; shift 2 ;;
    --extra) EXTRA=$2; shift 2 ;;
    --one) ONE=$2; shift 2 ;;  # internal: one run into directory $2
    *) echo "stream-loss.sh: unknown option '$1' (see the header of $0)" >&2; exit 3 ;;
  esac
done
[ -n "$BIN" ] && [ -x "$BIN/kairos-dds-probe" ] && [ -x "$BIN/kairos-netem" ] ||
  { echo "stream-loss.sh: --bin must name a build's bin/ with kairos-dds-probe and kairos-netem" >&2; exit 3; }
BIN=$(cd "$BIN" && pwd)
if [ $CAPTURE = 1 ] && ! command -v tcpdump >/dev/null; then
  echo "stream-loss.sh: --capture needs tcpdump (apt-get install tcpdump; tshark to decode)" >&2; exit 3
fi

# Cyclone's configuration as the backend builds it (dds/cyclone/src/cyclone_backend.cpp,
# default_config), plus tracing.
cyclone_trace_uri() {
  echo "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface autodetermine=\"true\"/></Interfaces>\
<AllowMulticast>default</AllowMulticast></General><Discovery><MaxAutoParticipantIndex>119</MaxAutoParticipantIndex>\
<SPDPInterval>1s</SPDPInterval></Discovery><Internal><MultipleReceiveThreads>false</MultipleReceiveThreads></Internal>\
<Tracing><Category>trace</Category><OutputFile>$1</OutputFile></Tracing></Domain></CycloneDDS>"
}

if [ "$ONE" != 0 ]; then
  # One run, in its own process so that lib.sh's cleanup trap covers exactly it.
  KN_LOGDIR=$ONE KN_BIN=$BIN
  # shellcheck source=../../distributed/lib.sh
  source "$HERE/../../distributed/lib.sh"
  kn_require
  kn_install_traps
  kn_hub_up
  kn_host_add a0 1
  kn_host_add a1 2 --delay "$DELAY" --loss "$LOSS" --seed "$SEED"
  if [ $CAPTURE = 1 ]; then
    # Inside the hosts (the relay's own ports stay untouched): the reader's eth0
    # sees what survived the relay, the writer's eth0 what was sent.
    kn_spawn cap-after "$(kn_ns a1)" 120 tcpdump -i eth0 -U -s 0 -w "$ONE/after-relay.pcap" udp
    kn_spawn cap-before "$(kn_ns a0)" 120 tcpdump -i eth0 -U -s 0 -w "$ONE/before-relay.pcap" udp
    sleep 1
  fi
  envr=() envw=()
  if [ $TRACE = 1 ]; then
    [ "$RV" = cyclone ] && envr=(CYCLONEDDS_URI="$(cyclone_trace_uri "$ONE/cyclone-reader.trace")")
    [ "$WV" = cyclone ] && envw=(CYCLONEDDS_URI="$(cyclone_trace_uri "$ONE/cyclone-writer.trace")")
  fi
  # shellcheck disable=SC2086
  kn_spawn reader "$(kn_ns a1)" 60 env "${envr[@]}" "$BIN/kairos-dds-probe" --dds "$RV" --domain "$DOMAIN" --role reader \
    --type state --qos stream --count "$COUNT" --expect-all --handshake --timeout-ms 40000 $EXTRA
  # shellcheck disable=SC2086
  kn_spawn writer "$(kn_ns a0)" 60 env "${envw[@]}" "$BIN/kairos-dds-probe" --dds "$WV" --domain "$DOMAIN" --role writer \
    --type state --qos stream --count "$COUNT" --period-us "$PERIOD" --handshake --timeout-ms 40000 $EXTRA
  rc_r=0 rc_w=0
  kn_wait reader || rc_r=$?
  kn_wait writer || rc_w=$?
  kn_relay_stop a1 >"$ONE/relay.txt"
  echo "reader=$rc_r writer=$rc_w"
  [ $rc_r = 0 ] && [ $rc_w = 0 ]
  exit
fi

[ "$(id -u)" = 0 ] || { echo "stream-loss.sh: needs root (network namespaces)" >&2; exit 2; }
mkdir -p "$OUT"
fail=0 gaps=0
for ((i = 1; i <= RUNS; i++)); do
  s=$SEED; [ $SAME = 1 ] || s=$((SEED + i - 1))
  dir="$OUT/run-$i"
  rm -rf "$dir"; mkdir -p "$dir"
  args=(--bin "$BIN" --writer "$WV" --reader "$RV" --delay "$DELAY" --loss "$LOSS" --seed "$s" --count "$COUNT"
        --period-us "$PERIOD" --extra "$EXTRA")
  [ $CAPTURE = 1 ] && args+=(--capture)
  [ $TRACE = 1 ] && args+=(--trace)
  res=$(bash "$0" "${args[@]}" --one "$dir" 2>"$dir/harness.log")
  rc=$?
  [ $rc = 77 ] && { echo "stream-loss.sh: $res"; exit 2; }
  gap=$(grep -h 'out of order/lost' "$dir/reader.log" 2>/dev/null | head -1)
  if [ $rc = 0 ]; then
    rm -rf "$dir"
  else
    fail=$((fail + 1))
    [ -n "$gap" ] && gaps=$((gaps + 1))
  fi
  echo "run $i seed $s: $res ${gap:+($gap)}"
done
echo "stream-loss: $WV -> $RV, delay $DELAY loss $LOSS, $COUNT samples every $PERIOD us:" \
  "$fail of $RUNS runs failed ($gaps with a gap in the stream); logs of failed runs in $OUT"
[ $fail = 0 ]
