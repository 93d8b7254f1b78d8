#!/bin/sh
# replay_check.sh KAIROS KAIROS_RECORD NODE SOURCE.mcap DOMAIN WORKDIR
# `kairos replay SOURCE` onto DOMAIN while a passive kairos-record (the
# checker) records that domain; then replay_compare.mjs: the checker must
# hold exactly the replayed samples (every kairos topic, same count, same
# bytes, same order). --lossless makes "exactly" a guarantee rather than luck
# under load: states and commands are written keep-all (the checker reads
# them keep-all), plans and statuses once their predecessor is acknowledged,
# and each best-effort swarm sample once every reliable sample before it is
# acknowledged, so it finds room in the checker's receive buffer.
# --rate 4: the 12 s catch in about 3 s of writes (the swarm waits, one
# heartbeat period each, stretch that; about 70 s at load 25-35).
set -u
kairos=$1 record=$2 node=$3 src=$4 domain=$5 work=$6
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work" || exit 2
"$record" --domain "$domain" --out "$work/checker.mcap" --ready-file "$work/ready" --start-timeout-s 240 \
  --idle-timeout-s 600 --viz-rate-hz 0 > "$work/checker.log" 2>&1 &
rec=$!
i=0
while [ ! -f "$work/ready" ]; do
  if ! kill -0 "$rec" 2>/dev/null; then
    echo "replay_check: the checker exited before it was ready:"; cat "$work/checker.log"; exit 2
  fi
  i=$((i + 1))
  if [ "$i" -gt 600 ]; then
    echo "replay_check: the checker was not ready within 60 s"; kill "$rec"; wait "$rec"; exit 2
  fi
  sleep 0.1
done
"$kairos" replay "$src" --domain "$domain" --rate 4 --wait-readers 1 --match-timeout-s 60 --lossless
rc=$?
# Every reliable sample is acknowledged when replay exits; the margin is for
# the last swarm samples, which nobody acknowledges.
sleep 1
kill -INT "$rec"
wait "$rec"
rrc=$?
cat "$work/checker.log"
if [ "$rc" -ne 0 ]; then echo "replay_check: kairos replay exited $rc"; exit 1; fi
if [ "$rrc" -ne 130 ]; then echo "replay_check: the checker exited $rrc, not 130 (SIGINT)"; exit 1; fi
exec "$node" "$here/replay_compare.mjs" "$src" "$work/checker.mcap" --min-topics 7
