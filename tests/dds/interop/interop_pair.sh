#!/usr/bin/env bash
# Cross-process (and cross-vendor) writer -> reader check with kairos-dds-probe.
#
#   interop_pair.sh PROBE WRITER_VENDOR READER_VENDOR TYPE ORDER DOMAIN [DELAY_MS]
#     ORDER    writer-first | reader-first: which process starts first
#     DELAY_MS pause between the two starts (default 500)
#
# Passes when the reader validates every field of the samples it gets (the
# probe checks them against the shared test pattern) and receives the last
# index, when the writer gets every acknowledgement (both exit 0), and when
# its first sample arrives within KAIROS_INTEROP_FIRST_MS
# (default 2000) of the start of the process that started LAST. Every process
# runs under `timeout`; nothing outlives the script.
# Prints one line: "interop W->R TYPE ORDER first_sample_after_last_start_ms=X".
set -u

PROBE=$1 WV=$2 RV=$3 TYPE=$4 ORDER=$5 DOMAIN=$6 DELAY_MS=${7:-500}
FIRST_LIMIT_MS=${KAIROS_INTEROP_FIRST_MS:-2000}
TIMEOUT_MS=8000
HARD_S=15   # outer bound per process (the probe bounds itself by TIMEOUT_MS)

# Best effort (swarm) samples sent before the reader side has matched the
# writer are lost by design, so the writer keeps publishing for a while; the
# reliable types write a short burst.
case $TYPE in
  swarm) WARGS=(--count 150 --period-us 20000) ; RCOUNT=150 ;;
  *)     WARGS=(--count 20 --period-us 1000) ; RCOUNT=20 ;;
esac

tmp=$(mktemp -d "${TMPDIR:-/tmp}/kairos-interop.XXXXXX")
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  sleep 0.2
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  rm -rf "$tmp"
}
trap cleanup EXIT INT TERM

now_ns() { date +%s%N; }

start_writer() {
  w_start=$(now_ns)
  timeout -k 2 "$HARD_S" "$PROBE" --dds "$WV" --domain "$DOMAIN" --role writer --type "$TYPE" \
    "${WARGS[@]}" --timeout-ms "$TIMEOUT_MS" >"$tmp/writer.out" 2>&1 &
  wpid=$!
  pids+=("$wpid")
}
start_reader() {
  r_start=$(now_ns)
  timeout -k 2 "$HARD_S" "$PROBE" --dds "$RV" --domain "$DOMAIN" --role reader --type "$TYPE" \
    --count "$RCOUNT" --timeout-ms "$TIMEOUT_MS" --stay-ms "$((HARD_S * 1000))" >"$tmp/reader.out" 2>&1 &
  rpid=$!
  pids+=("$rpid")
}

delay_s=$(awk -v d="$DELAY_MS" 'BEGIN { printf "%.3f", d / 1000 }')
case $ORDER in
  writer-first) start_writer; sleep "$delay_s"; start_reader ;;
  reader-first) start_reader; sleep "$delay_s"; start_writer ;;
  *) echo "usage: ORDER must be writer-first or reader-first" >&2; exit 3 ;;
esac

# The reader stays up after its last sample (--stay-ms) so that it
# acknowledges it; it is stopped once the writer is done, or has timed out.
wait "$wpid"; wrc=$?
kill -TERM "$rpid" 2>/dev/null
wait "$rpid"; rrc=$?

echo "--- writer ($WV, rc=$wrc)"; cat "$tmp/writer.out"
echo "--- reader ($RV, rc=$rrc)"; cat "$tmp/reader.out"

fail=0
if [ "$rrc" -ne 0 ]; then echo "FAIL: reader exit code $rrc"; fail=1; fi
if [ "$wrc" -ne 0 ]; then echo "FAIL: writer exit code $wrc"; fail=1; fi

# first_sample_ms is measured from the reader's exec.
first=$(sed -n 's/.*first_sample_ms=\([0-9.]*\).*/\1/p' "$tmp/reader.out" | head -n1)
if [ -z "$first" ]; then
  echo "FAIL: reader printed no first_sample_ms"
  fail=1
else
  last_start=$(( r_start > w_start ? r_start : w_start ))
  after=$(awk -v f="$first" -v rs="$r_start" -v ls="$last_start" \
    'BEGIN { printf "%.1f", f + (rs - ls) / 1e6 }')
  echo "interop $WV->$RV $TYPE $ORDER first_sample_after_last_start_ms=$after"
  if awk -v a="$after" -v l="$FIRST_LIMIT_MS" 'BEGIN { exit !(a > l) }'; then
    echo "FAIL: first sample $after ms after the last process started (limit $FIRST_LIMIT_MS ms)"
    fail=1
  fi
fi
exit $fail
