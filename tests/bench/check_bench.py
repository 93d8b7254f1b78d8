#!/usr/bin/python3
"""Smoke test of kairos-bench: runs one benchmark briefly and checks that it
wrote valid JSON with the required keys (no timing assertions).

  check_bench.py KAIROS_BENCH OUT_DIR latency|scale|network [kairos-bench args...]

Exit 0 pass, 1 fail, 77 skip (network: kairos-bench exit 4, no root/namespaces).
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


KIND = {"off": "NONE", "sign": "SIGN", "encrypt": "ENCRYPT"}


def security_levels(extra):
    """The levels of a --security LIST argument (["off"] without one)."""
    if "--security" not in extra:
        return ["off"]
    return extra[extra.index("--security") + 1].split(",")


def check_secure_point(p, out):
    """A scale point at a protected level ran `kairos run --secure DIR` with a
    DIR whose governance declares that level's RTPS protection."""
    level = p.get("security")
    if level not in KIND:
        fail("point N=%r has security %r" % (p.get("agents"), level))
    if p.get("protection_kind") != KIND[level]:
        fail("N=%r %s: protection_kind %r" % (p["agents"], level, p.get("protection_kind")))
    cmd = p.get("command", [])
    if level == "off":
        if "--secure" in cmd:
            fail("N=%r off ran with --secure: %r" % (p["agents"], cmd))
        return
    if "--secure" not in cmd:
        fail("N=%r %s: kairos run had no --secure: %r" % (p["agents"], level, cmd))
    gov = os.path.join(cmd[cmd.index("--secure") + 1], "governance.xml")
    with open(gov) as f:
        text = f.read()
    if "<rtps_protection_kind>%s</rtps_protection_kind>" % KIND[level] not in text:
        fail("%s does not declare rtps_protection_kind %s" % (gov, KIND[level]))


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
        levels = security_levels(extra)
        if [e.get("security") for e in j.get("by_security", [])] != levels or j.get("security") != levels[0]:
            fail("latency.json security %r, by_security %r, asked %r"
                 % (j.get("security"), [e.get("security") for e in j.get("by_security", [])], levels))
        for e in j["by_security"]:
            if e.get("protection_kind") != KIND[e["security"]] or not is_num(e.get("ratio_p50")) \
                    or not is_num(e["kairos_rtt_us"].get("p50")):
                fail("by_security entry %r" % e)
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
        # Exit 1 is a run that failed its flight criteria (figures still
        # written): a failure here, as the smoke points are ordinary catches.
        if r.returncode != 0:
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
            if p["success"] is not True:
                fail("N=%r: success %r (max arrival error %r m, see %s)"
                     % (p.get("agents"), p["success"], p.get("max_arrival_error_m"), out))
            if p["mode"] == "realtime" and not is_num(p["late_fraction"]):
                fail("late_fraction %r" % p["late_fraction"])
            check_secure_point(p, out)
            # The flight's costs (docs/scaling.md): both kinds used CPU, and
            # every vehicle-step sends a state and a command (2 datagrams; the
            # namespace's count can only add other traffic), less what the
            # window's 200 ms sampling can cut off a run of a few seconds.
            fl = p.get("flight")
            if not isinstance(fl, dict):
                fail("N=%r: no flight costs (%r)" % (p.get("agents"), fl))
            for k in ("sim_cpu_us_per_vehicle_step", "agent_cpu_us_per_vehicle_step"):
                if not is_num(fl.get(k)) or fl[k] <= 0:
                    fail("N=%r: flight %s %r" % (p.get("agents"), k, fl.get(k)))
            dg = fl.get("udp_datagrams_per_step")
            if not is_num(dg) or dg < 1.5 * p["agents"]:
                fail("N=%r: flight udp_datagrams_per_step %r < 1.5 per vehicle" % (p.get("agents"), dg))
            if "--raw" in extra:  # the bare prototype ran in the same mode
                k = "raw_late_fraction" if p["mode"] == "realtime" else "raw_realtime_factor"
                if not is_num(p.get(k)) or p[k] < 0:
                    fail("--raw: %s %r (raw: %r)" % (k, p.get(k), p.get("raw")))
        levels = security_levels(extra)
        for n in sorted({p["agents"] for p in j}):
            ran = [p["security"] for p in j if p["agents"] == n]
            if ran != levels:
                fail("N=%d ran security levels %r, asked %r" % (n, ran, levels))
            if "off" in levels:
                for p in j:
                    if p["agents"] == n and p["security"] != "off" and not is_num(p.get("rtf_ratio_over_off")):
                        fail("N=%d %s: rtf_ratio_over_off %r" % (n, p["security"], p.get("rtf_ratio_over_off")))
        if not os.path.getsize(os.path.join(out, "scale.png")):
            fail("scale.png empty")
        print("ok: " + ", ".join("N=%d %s rtf %.2f rss %.1f MB" % (p["agents"], p["security"], p["realtime_factor"],
                                                                  p["rss_mb_per_agent"]) for p in j))
    elif kind == "network":
        if r.returncode == 4:
            print("SKIP: kairos-bench network needs root and network namespaces")
            sys.exit(77)
        if r.returncode != 0:
            fail("kairos-bench network exited %d" % r.returncode)
        with open(os.path.join(out, "network.json")) as f:
            j = json.load(f)
        for k in ("points", "tolerated_delay_ms", "tolerance_m", "t_b_s", "topology"):
            if k not in j:
                fail("network.json has no '%s'" % k)
        pts = j["points"]
        if not pts:
            fail("network.json has no points")
        for p in pts:
            for k in ("dds", "delay_ms", "loss_pct", "arrival_error_m", "arrival_error_max_m", "rms_error_after_tb_max_m",
                      "diverged", "within_tolerance", "p99_age_steps", "run_dir"):
                if k not in p:
                    fail("point %r has no '%s'" % ((p.get("dds"), p.get("delay_ms"), p.get("loss_pct")), k))
            if not isinstance(p["diverged"], bool) or not isinstance(p["within_tolerance"], bool):
                fail("diverged / within_tolerance not booleans")
            if p["loss_pct"] > 0 and not is_num(p.get("measured_loss_pct_from_sim")):
                fail("no measured relay loss at %g %%" % p["loss_pct"])
            if not os.path.isfile(os.path.join(p["run_dir"], "metrics.json")):
                fail("run directory %s has no metrics.json" % p["run_dir"])
        # The unimpaired point is an ordinary real-time catch: it must arrive.
        zero = [p for p in pts if p["delay_ms"] == 0]
        if not zero or not all(p["within_tolerance"] and not p["diverged"] for p in zero):
            fail("the 0 ms point did not arrive within %g m: %r" % (j["tolerance_m"], [p["arrival_error_max_m"] for p in zero]))
        for spec, by_loss in j["tolerated_delay_ms"].items():
            for loss, d in by_loss.items():
                if d is not None and not is_num(d):
                    fail("tolerated_delay_ms[%s][%s] = %r" % (spec, loss, d))
        if not os.path.getsize(os.path.join(out, "network.png")):
            fail("network.png empty")
        print("ok: " + ", ".join("%s %g ms %g %%: e(t_b) %s" % (p["dds"], p["delay_ms"], p["loss_pct"],
                                 "diverged" if p["diverged"] else "%.2f mm" % (1e3 * p["arrival_error_max_m"]))
                                 for p in pts) + "; tolerated " + json.dumps(j["tolerated_delay_ms"]))
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
