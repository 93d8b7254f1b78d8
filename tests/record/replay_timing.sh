#!/bin/sh
# replay_timing.sh KAIROS FILE.mcap DOMAIN RATE
# kairos replay keeps the recorded timing: the writes of a recording that
# spans S s of log time take S / RATE of wall time. Never less (each sample
# waits for its due time; the measured span is printed to 0.1 s, so 0.05 s
# below is allowed), and at most 3 s more (startup of the pacing loop and a
# loaded host's late wake-ups; no reader here, so nothing else waits).
set -u
kairos=$1 file=$2 domain=$3 rate=$4
out=$("$kairos" replay "$file" --domain "$domain" --rate "$rate" 2>&1)
rc=$?
echo "$out"
[ "$rc" -eq 0 ] || { echo "replay_timing: kairos replay exited $rc"; exit 1; }
span=$(echo "$out" | sed -n 's/.*(\([0-9.]*\) s recorded).*/\1/p')
wall=$(echo "$out" | sed -n 's/.*samples written in \([0-9.]*\) s.*/\1/p')
[ -n "$span" ] && [ -n "$wall" ] || { echo "replay_timing: no span or wall time in the output"; exit 1; }
awk -v s="$span" -v w="$wall" -v r="$rate" 'BEGIN {
  lo = (s - 0.05) / r; hi = s / r + 3.0
  printf "replay_timing: %.1f s recorded at rate %g: %.2f s of writes, expected %.2f..%.2f\n", s, r, w, lo, hi
  exit !(w >= lo && w <= hi) }'
