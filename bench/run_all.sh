#!/usr/bin/env bash
# Runs the benchmarks of the README's results table back to back (about 20 min
# on 2 cores, 30 with Fast DDS at N = 64, plus ~15 for the security runs;
# nothing else should run meanwhile)
# and prints the table. Each benchmark's exit code is reported; the table
# says which targets are met.
#
#   bench/run_all.sh [OUT]        OUT defaults to bench-out/
set -uo pipefail   # not -e: a benchmark that misses (exit 1) must not stop the others
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="${1:-$ROOT/bench-out}"
BIN="${KAIROS_BUILD_DIR:-$ROOT/build}/bin"
mkdir -p "$OUT" || exit 3
cd "$ROOT" || exit 3
run() { "$BIN/kairos-bench" "$@"; echo "run_all: kairos-bench $* -> exit $?" >&2; }
for v in cyclone fastdds; do
  run latency --dds "$v" --samples 10000 --out "$OUT/latency-$v"
done
for v in cyclone fastdds; do
  run scale --dds "$v" --raw --out "$OUT/scale-$v-lockstep"
done
run scale --dds cyclone --mode realtime --raw --agents 1,2,4,8,16 --out "$OUT/scale-cyclone-realtime"
run scale --dds fastdds --mode realtime --agents 1,4,16 --out "$OUT/scale-fastdds-realtime"
# DDS Security (issue 13): off / SIGN / ENCRYPT interleaved in one run per vendor.
for v in cyclone fastdds; do
  run latency --dds "$v" --samples 3000 --rounds 3 --security off,sign,encrypt --out "$OUT/latency-security-$v"
  run scale --dds "$v" --agents 1,16 --security off,sign,encrypt --out "$OUT/scale-security-$v"
done
/usr/bin/python3 "$ROOT/bench/results_table.py" "$OUT"/latency-cyclone "$OUT"/latency-fastdds \
  "$OUT"/scale-cyclone-lockstep "$OUT"/scale-fastdds-lockstep "$OUT"/scale-cyclone-realtime "$OUT"/scale-fastdds-realtime \
  "$OUT"/latency-security-cyclone "$OUT"/latency-security-fastdds "$OUT"/scale-security-cyclone "$OUT"/scale-security-fastdds \
  | tee "$OUT/results.md"
