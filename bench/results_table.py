#!/usr/bin/python3
"""Markdown results table (with the targets) from kairos-bench output dirs.

  results_table.py DIR...   each DIR holds latency.json or scale.json
"""
import datetime
import json
import os
import subprocess
import sys


def host():
    cpu = "?"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    nproc = subprocess.run(["nproc"], capture_output=True, text=True).stdout.strip()
    try:
        load = open("/proc/loadavg").read().split()[:3]
    except OSError:
        load = ["?"]
    return "nproc %s, CPU %s, %s, load average now %s" % (nproc, cpu, datetime.date.today().isoformat(), " ".join(load))


def met(ok):
    return "met" if ok else "**not met**"


def fmt(x, f="%.2f"):
    return "n/a" if x is None else f % x


LEVELS = ("off", "sign", "encrypt")


def security_table(lat, scale):
    """Per vendor and DDS Security level: the closed-loop latency (and its ratio
    to the always-plain bare ping-pong and to kairos without security) and the
    lockstep real-time factor at N = 1 and 16 (and its ratio to the plain run)."""
    lat_by = {(j["dds"], e["security"]): e for j in lat for e in j.get("by_security", [])}
    rtf = {(p["dds"], p.get("security", "off"), p["agents"]): p for p in scale if p["mode"] == "lockstep"}
    keys = sorted({k[:2] for k in rtf} | set(lat_by), key=lambda k: (k[0], LEVELS.index(k[1])))
    if all(level == "off" for _, level in keys):
        return
    def rtf_cell(p, ratio=False):
        """The real-time factor (or its ratio to the plain run), marked when the run lost vehicles or never started."""
        if not p:
            return "n/a"
        if p.get("realtime_factor") is None:
            return "timed out" if p.get("timed_out") else "start failed"
        if ratio:
            return "-" if p.get("security", "off") == "off" else fmt(p.get("rtf_ratio_over_off"))
        return fmt(p["realtime_factor"]) + (" (%d lost)" % p["lost_vehicles"] if p.get("lost_vehicles") else "")

    print("| dds | security | latency p50 / p99 [us] | ratio to bare (plain) p50 / p99 | ratio to off p50 / p99 "
          "| lockstep rtf N = 1 / 16 | ratio to off N = 1 / 16 |")
    print("|---|---|---|---|---|---|---|")
    for dds, level in keys:
        e = lat_by.get((dds, level))
        k = e["kairos_rtt_us"] if e else {}
        p1, p16 = rtf.get((dds, level, 1), {}), rtf.get((dds, level, 16), {})
        print("| %s | %s | %s / %s | %s / %s | %s / %s | %s / %s | %s / %s |" % (
            dds, level, fmt(k.get("p50"), "%.1f"), fmt(k.get("p99"), "%.1f"),
            fmt(e and e["ratio_p50"]), fmt(e and e["ratio_p99"]),
            fmt(e and e.get("ratio_p50_over_off")) if level != "off" else "-", fmt(e and e.get("ratio_p99_over_off")) if level != "off" else "-",
            rtf_cell(p1), rtf_cell(p16), rtf_cell(p1, True), rtf_cell(p16, True)))
    print()


RTF_TARGET = {("cyclone", 1): 15.0, ("cyclone", 16): 1.5, ("fastdds", 1): 5.0, ("fastdds", 16): 0.4}
RSS_TARGET = {"cyclone": 10.0, "fastdds": 20.0}


def main(dirs):
    lat, scale = [], []
    for d in dirs:
        if os.path.exists(os.path.join(d, "latency.json")):
            lat.append(json.load(open(os.path.join(d, "latency.json"))))
        if os.path.exists(os.path.join(d, "scale.json")):
            scale.extend(json.load(open(os.path.join(d, "scale.json"))))
    print("Machine: " + host() + "\n")
    if lat:
        print("| latency (1 vehicle, lockstep) | samples | kairos p50 / p90 / p99 / max [us] | raw p50 / p90 / p99 / max [us] "
              "| ratio p50 (<= 1.25) | ratio p99 (<= 1.5) | ddsperf half-RTT p50 / p99 [us] |")
        print("|---|---|---|---|---|---|---|")
        for j in lat:
            k, r = j["kairos_rtt_us"], j["raw_rtt_us"]
            dp = j.get("ddsperf", {}).get("half_rtt_us") or {}
            print("| %s | %d | %s / %s / %s / %s | %s / %s / %s / %s | %.2f %s | %.2f %s | %s / %s |" % (
                j["dds"] + ("" if j.get("security", "off") == "off" else " (security %s)" % j["security"]), j["samples"],
                fmt(k["p50"], "%.1f"), fmt(k.get("p90"), "%.1f"), fmt(k["p99"], "%.1f"),
                fmt(k["max"], "%.0f"), fmt(r["p50"], "%.1f"), fmt(r["p90"], "%.1f"), fmt(r["p99"], "%.1f"),
                fmt(r["max"], "%.0f"), j["ratio_p50"], met(j["ratio_p50"] <= 1.25), j["ratio_p99"],
                met(j["ratio_p99"] <= 1.5), fmt(dp.get("p50"), "%.1f"), fmt(dp.get("p99"), "%.1f")))
        print()
    security_table(lat, scale)
    if scale:
        print("| dds | mode | N | real-time factor | bare prototype rtf (same run) | kairos/bare | late fraction | p99 age [steps] "
              "| VmRSS/agent [MB] (anon, pss) | discovery [s] | max e(t_b) [mm] | every e(t_b) <= 5 mm | targets |")
        print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for p in sorted(scale, key=lambda p: (p["dds"], p["mode"], p["agents"], LEVELS.index(p.get("security", "off")))):
            notes = []
            key = (p["dds"], p["agents"]) if p.get("security", "off") == "off" else None  # the targets are for plain runs
            if p["mode"] == "lockstep" and key in RTF_TARGET and p.get("realtime_factor") is not None:
                notes.append("rtf >= %g %s" % (RTF_TARGET[key], met(p["realtime_factor"] >= RTF_TARGET[key])))
            if p["mode"] == "realtime" and p["dds"] == "cyclone" and p["agents"] == 16 and p.get("late_fraction") is not None:
                notes.append("late <= 1 %% %s" % met(p["late_fraction"] <= 0.01))
            if key and p.get("rss_mb_per_agent") is not None:
                notes.append("RSS <= %g MB %s" % (RSS_TARGET[p["dds"]], met(p["rss_mb_per_agent"] <= RSS_TARGET[p["dds"]])))
            if p["agents"] == 64:
                notes.append("N=64 completes within 5 mm %s" % met(bool(p.get("success"))))
                if p.get("discovery_s") is not None:
                    notes.append("matched <= 10 s %s" % met(p["discovery_s"] <= 10.0))
            if p.get("lost_vehicles"):
                notes.append("%d vehicle(s) LOST (rtf after the loss is not comparable)" % p["lost_vehicles"])
            if p.get("max_arrival_error_m") == 0 and not p.get("success"):
                p["max_arrival_error_m"] = None  # older scale.json: non-finite errors were skipped
            if p.get("timed_out"):
                notes.append("TIMED OUT (%s)" % p.get("note", ""))
            print("| %s | %s | %d | %s | %s | %s | %s | %s | %s (%s, %s) | %s | %s | %s | %s |" % (
                p["dds"], p["mode"] + ("" if p.get("security", "off") == "off" else ", " + p["security"]), p["agents"], fmt(p.get("realtime_factor")), fmt(p.get("raw_realtime_factor")),
                fmt(p.get("rtf_ratio_kairos_over_raw")),
                (fmt(p.get("late_fraction"), "%.4f") + (" (bare %.4f)" % p["raw_late_fraction"] if p.get("raw_late_fraction") is not None else ""))
                if p["mode"] == "realtime" else "-",
                fmt(p.get("p99_age_steps"), "%.0f") if p["mode"] == "realtime" else "-",
                fmt(p.get("rss_mb_per_agent"), "%.1f"), fmt(p.get("rss_anon_mb_per_agent"), "%.1f"),
                fmt(p.get("pss_mb_per_agent"), "%.1f"), fmt(p.get("discovery_s"), "%.1f"),
                fmt(1e3 * p["max_arrival_error_m"] if p.get("max_arrival_error_m") is not None else None, "%.2f"),
                "yes" if p.get("success") else "**no**", "; ".join(notes)))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
