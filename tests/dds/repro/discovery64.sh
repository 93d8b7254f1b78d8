#!/usr/bin/env bash
# N kairos-dds-probe --role discover processes on one host and domain (what
# dds.conformance.<vendor>.discovery64 runs), repeated: per run, how many
# processes succeeded, and for every other one its exit status, the phase it
# had reached and the last lines it printed (stdout and stderr).
#
#   discovery64.sh --bin BUILD/bin [--dds fastdds|cyclone] [--runs R] [--n N]
#                  [--timeout-ms T] [--out DIR] [--lease-ms L]
#
# --lease-ms L (Fast DDS): participant lease L ms, announcements every L/4, through
# an XML default profile (the backend keeps what the XML sets; its own default is
# 5000 / 1000). A remote participant's lease timer fires about once per lease, so a
# shorter lease makes the race of docs/dds.md ("an assertion in the participant
# lease check") proportionally more frequent.
#
# Phases: "discovering" (no result yet), "matched" (saw all others),
# "all done" (every peer reported done: only the linger and the shutdown are left).
# Domain: KAIROS_REPRO_DOMAIN (default 228). Exit: 0 every run clean, 1 not, 3 usage.
set -u -o pipefail
BIN="" DDS=fastdds RUNS=10 N=64 TMO=30000 OUT=/tmp/kairos-repro-discovery DOMAIN=${KAIROS_REPRO_DOMAIN:-228} LEASE=
while [ $# -gt 0 ]; do
  case $1 in
    --bin) BIN=$2; shift 2 ;;
    --dds) DDS=$2; shift 2 ;;
    --runs) RUNS=$2; shift 2 ;;
    --n) N=$2; shift 2 ;;
    --timeout-ms) TMO=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    --lease-ms) LEASE=$2; shift 2 ;;
    *) echo "discovery64.sh: unknown option '$1' (see the header of $0)" >&2; exit 3 ;;
  esac
done
[ -n "$BIN" ] && [ -x "$BIN/kairos-dds-probe" ] || { echo "discovery64.sh: --bin must name a build's bin/ with kairos-dds-probe" >&2; exit 3; }
mkdir -p "$OUT"
if [ -n "$LEASE" ]; then
  cat >"$OUT/lease.xml" <<XML
<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="kairos_repro_lease" is_default_profile="true">
    <rtps><builtin><discovery_config>
      <leaseDuration><sec>$((LEASE / 1000))</sec><nanosec>$((LEASE % 1000 * 1000000))</nanosec></leaseDuration>
      <leaseAnnouncement><sec>$((LEASE / 4000))</sec><nanosec>$((LEASE / 4 % 1000 * 1000000))</nanosec></leaseAnnouncement>
    </discovery_config></builtin></rtps>
  </participant>
</profiles>
XML
  export FASTRTPS_DEFAULT_PROFILES_FILE="$OUT/lease.xml"
fi
bad_runs=0
for ((r = 1; r <= RUNS; r++)); do
  dir="$OUT/run-$r"
  rm -rf "$dir"; mkdir -p "$dir"
  pids=()
  for ((i = 0; i < N; i++)); do
    timeout -k 5 $((TMO / 500 + 30)) "$BIN/kairos-dds-probe" --dds "$DDS" --domain "$DOMAIN" --role discover \
      --peers "$N" --timeout-ms "$TMO" --linger-ms 200 >"$dir/p$i.log" 2>&1 &
    pids+=($!)
  done
  ok=0 report=""
  for ((i = 0; i < N; i++)); do
    rc=0
    wait "${pids[$i]}" || rc=$?
    if [ $rc = 0 ]; then ok=$((ok + 1)); rm -f "$dir/p$i.log"; continue; fi
    phase=discovering
    grep -q '^discover matched' "$dir/p$i.log" && phase=matched
    grep -q '^discover: all .* peers done' "$dir/p$i.log" && phase="all done"
    report+="  p$i: exit $rc ($([ $rc -gt 128 ] && kill -l $((rc - 128)) 2>/dev/null)) after phase '$phase': $(tail -2 "$dir/p$i.log" | tr '\n' '|')"$'\n'
  done
  echo "run $r: $ok/$N ok"
  [ -n "$report" ] && printf '%s' "$report"
  [ $ok = "$N" ] && rm -rf "$dir" || bad_runs=$((bad_runs + 1))
done
echo "discovery64: $DDS, $N participants${LEASE:+, lease $LEASE ms}: $bad_runs of $RUNS runs had a failing participant (logs in $OUT)"
[ $bad_runs = 0 ]
