#!/usr/bin/python3
"""Smoke test of kairos-bench: runs one benchmark briefly and checks that it
wrote valid JSON with the required keys (no timing assertions).

  check_bench.py KAIROS_BENCH OUT_DIR latency|scale [kairos-bench args...]
"""
import json
import math
import os
import shutil
import subprocess
import sys

PCT = ("p50", "p90", "p99", "max")
SCALE_KEYS = ("agents", "mode", "dds", "realtime_factor", "late_fraction", "p99_age_steps",
              "rss_mb_per_agent", "discovery_s", "success")


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def is_num(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    exe, out, kind, extra = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
    shutil.rmtree(out, ignore_errors=True)
    cmd = [exe, kind, "--out", out] + extra
    print("running: " + " ".join(cmd), flush=True)
    r = subprocess.run(cmd, timeout=240)
    if kind == "latency":
        if r.returncode != 0:
            fail("kairos-bench latency exited %d" % r.returncode)
        with open(os.path.join(out, "latency.json")) as f:
            j = json.load(f)
        for k in ("dds", "samples", "kairos_rtt_us", "raw_rtt_us", "ratio_p50", "ratio_p99", "ddsperf"):
            if k not in j:
                fail("latency.json has no '%s'" % k)
        for side in ("kairos_rtt_us", "raw_rtt_us"):
            for p in PCT:
                if not is_num(j[side].get(p)) or j[side][p] <= 0:
                    fail("latency.json %s.%s = %r" % (side, p, j[side].get(p)))
        if not is_num(j["ratio_p50"]) or not is_num(j["ratio_p99"]):
            fail("ratios not numbers")
        if not isinstance(j["ddsperf"], dict):
            fail("ddsperf is not an object")
        with open(os.path.join(out, "latency_samples.csv")) as f:
            header = f.readline().strip()
            rows = sum(1 for _ in f)
        if header != "source,round,step,rtt_ns" or rows < 2:
            fail("latency_samples.csv: header %r, %d rows" % (header, rows))
        if not os.path.getsize(os.path.join(out, "latency_cdf.png")):
            fail("latency_cdf.png empty")
        print("ok: kairos p50 %.1f us, raw p50 %.1f us, ratio p50 %.2f p99 %.2f, %d samples"
              % (j["kairos_rtt_us"]["p50"], j["raw_rtt_us"]["p50"], j["ratio_p50"], j["ratio_p99"], rows))
    elif kind == "scale":
        if r.returncode not in (0, 1):  # 1: a flight criterion failed; the figures are still written
            fail("kairos-bench scale exited %d" % r.returncode)
        with open(os.path.join(out, "scale.json")) as f:
            j = json.load(f)
        if not isinstance(j, list) or not j:
            fail("scale.json is not a non-empty list")
        for p in j:
            for k in SCALE_KEYS:
                if k not in p:
                    fail("scale.json point %r has no '%s'" % (p.get("agents"), k))
            if not is_num(p["realtime_factor"]) or p["realtime_factor"] <= 0:
                fail("realtime_factor %r" % p["realtime_factor"])
            if not is_num(p["rss_mb_per_agent"]) or p["rss_mb_per_agent"] <= 0:
                fail("rss_mb_per_agent %r" % p["rss_mb_per_agent"])
            if not is_num(p["discovery_s"]):
                fail("discovery_s %r" % p["discovery_s"])
            if not isinstance(p["success"], bool):
                fail("success is not a bool")
            if p["mode"] == "realtime" and not is_num(p["late_fraction"]):
                fail("late_fraction %r" % p["late_fraction"])
        if not os.path.getsize(os.path.join(out, "scale.png")):
            fail("scale.png empty")
        print("ok: " + ", ".join("N=%d rtf %.2f rss %.1f MB" % (p["agents"], p["realtime_factor"], p["rss_mb_per_agent"])
                                 for p in j))
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
