#!/usr/bin/env bash
# In-process scale: `kairos run --inprocess scenarios/catch.yaml --agents N`
# on one core, twice with the same seed. Prints the real-time factor of each
# run, the run directory size, and whether both runs wrote the same bytes.
#   bench/inprocess_scale.sh [N=1000] [BUILD=build]
set -euo pipefail
N="${1:-1000}"
BUILD="${2:-build}"
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
OUT="$(mktemp -d /tmp/kairos-scale-XXXXXX)"
trap 'rm -rf "$OUT"' EXIT
for run in a b; do
  taskset -c 0 "$ROOT/$BUILD/bin/kairos" run "$ROOT/scenarios/catch.yaml" --inprocess --agents "$N" --no-plot \
    --out "$OUT/$run" > "$OUT/$run.txt"
  /usr/bin/python3 - "$OUT/$run/metrics.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
v = m["vehicles"]
print(f"agents={m['agents']} realtime_factor={m['realtime_factor']:.2f} wall_s={m['wall_s']:.2f} "
      f"max_arrival_mm={max(x['arrival_error_m'] for x in v) * 1e3:.2f} min_separation_m={m['min_separation_m']:.3f} "
      f"success={m['success']}")
PY
done
du -sh "$OUT/a" | awk '{print "run directory size: " $1}'
if cmp -s "$OUT/a/trajectory.csv" "$OUT/b/trajectory.csv"; then echo "trajectory.csv identical: yes"; else echo "trajectory.csv identical: NO"; exit 1; fi
