#!/usr/bin/python3
"""Plots for kairos-bench (run with Debian's /usr/bin/python3, which has matplotlib).

  plot_bench.py latency DIR   DIR/latency_samples.csv -> DIR/latency_cdf.png
  plot_bench.py scale DIR     DIR/scale.json          -> DIR/scale.png
  plot_bench.py network DIR   DIR/network.json        -> DIR/network.png
"""
import csv
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def latency(d):
    data = {}
    with open(d + "/latency_samples.csv") as f:
        for row in csv.DictReader(f):
            data.setdefault(row["source"], []).append(int(row["rtt_ns"]) / 1000.0)
    meta = {}
    try:
        with open(d + "/latency.json") as f:
            meta = json.load(f)
    except (OSError, ValueError):
        pass
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name, v in sorted(data.items()):
        v.sort()
        n = len(v)
        ys = [(i + 1) / n for i in range(n)]
        p50 = v[n // 2]
        ax.plot(v, ys, label="%s (n=%d, p50 %.1f us, p99 %.1f us)" % (name, n, p50, v[min(n - 1, int(0.99 * n))]))
    dp = meta.get("ddsperf", {}).get("rtt_us_approx")
    if dp and dp.get("p50"):
        ax.axvline(dp["p50"], color="gray", ls=":", label="ddsperf 2 x half-RTT p50 %.1f us" % dp["p50"])
    ax.set_xscale("log")
    ax.set_xlabel("round trip state -> command [us] (log)")
    ax.set_ylabel("CDF")
    ax.set_title("kairos closed loop vs raw %s ping-pong (ratio p50 %.2f, p99 %.2f)"
                 % (meta.get("dds", "?"), meta.get("ratio_p50", 0), meta.get("ratio_p99", 0)), fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(d + "/latency_cdf.png", dpi=110)


def scale(d):
    with open(d + "/scale.json") as f:
        pts = json.load(f)
    pts = [p for p in pts if p.get("realtime_factor") is not None]
    if not pts:
        return
    mode = pts[0].get("mode", "?")
    dds = pts[0].get("dds", "?")
    fig, axs = plt.subplots(2, 2, figsize=(10, 7))
    levels = list(dict.fromkeys(p.get("security", "off") for p in pts))  # kairos-bench scale --security
    for level in levels:
        sub = [p for p in pts if p.get("security", "off") == level]
        n = [p["agents"] for p in sub]
        tag = "" if levels == ["off"] else " (security %s)" % level
        ax = axs[0][0]
        if mode == "lockstep":
            ax.plot(n, [p["realtime_factor"] for p in sub], "o-", label="real-time factor" + tag)
        else:
            ax.plot(n, [100.0 * (p.get("late_fraction") or 0) for p in sub], "o-", label="late commands [%]" + tag)
            ax.plot(n, [p.get("p99_age_steps") or 0 for p in sub], "s-", label="p99 command age [steps]" + tag)
        axs[0][1].plot(n, [p.get("rss_mb_per_agent") or 0 for p in sub], "o-", label="mean of peaks" + tag)
        axs[0][1].plot(n, [p.get("rss_mb_per_agent_max") or 0 for p in sub], "s--", label="max" + tag)
        axs[1][0].plot(n, [p.get("discovery_s") or 0 for p in sub], "o-", label=tag.strip() or None)
        axs[1][1].plot(n, [1e3 * (p.get("max_arrival_error_m") or 0) for p in sub], "o-", label=tag.strip() or None)
    ax = axs[0][0]
    if mode == "lockstep":
        ax.set_ylabel("real-time factor (sim s / wall s)")
        ax.axhline(1.0, color="gray", ls=":")
        ax.set_yscale("log")
    ax.legend(fontsize=8)
    axs[0][1].set_ylabel("agent VmRSS [MB]")
    axs[0][1].legend(fontsize=8)
    axs[1][0].set_ylabel("time to all matched & ready [s]")
    axs[1][1].axhline(5.0, color="red", ls=":", label="5 mm")
    axs[1][1].set_ylabel("max e(t_b) [mm]")
    axs[1][1].legend(fontsize=8)
    for row in axs:
        for a in row:
            a.set_xscale("log", base=2)
            a.set_xlabel("agents N")
            a.grid(True, alpha=0.3)
    fig.suptitle("kairos scale: %s, %s" % (dds, mode))
    fig.tight_layout()
    fig.savefig(d + "/scale.png", dpi=100)


def network(d):
    with open(d + "/network.json") as f:
        doc = json.load(f)
    pts = [p for p in doc["points"] if "run_dir" in p]
    if not pts:
        return
    tol_mm = 1e3 * doc.get("tolerance_m", 0.01)
    ceiling = 1e4  # [mm] where diverged runs are drawn
    colors = {"cyclone": "tab:blue", "fastdds": "tab:orange", "mixed": "tab:green"}
    styles = ["o-", "s--", "^:", "d-."]
    losses = sorted({p["loss_pct"] for p in pts})
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.8))
    for ax, key, label in ((axs[0], "arrival_error_max_m", "max over vehicles of e(t_b) [mm]"),
                           (axs[1], "rms_error_after_tb_max_m", "max over vehicles of RMS error after t_b (on the circle) [mm]")):
        for spec in sorted({p["dds"] for p in pts}):
            for i, loss in enumerate(losses):
                sel = sorted((p for p in pts if p["dds"] == spec and p["loss_pct"] == loss), key=lambda p: p["delay_ms"])
                if not sel:
                    continue
                xs = [p["delay_ms"] for p in sel]
                ys = [1e3 * p[key] if p.get(key) is not None and not p.get("diverged") else ceiling for p in sel]
                ax.plot(xs, ys, styles[i % len(styles)], color=colors.get(spec, "k"), ms=4,
                        label="%s, loss %g %%" % (spec, loss))
                bad = [(x, y) for x, y, p in zip(xs, ys, sel) if p.get("diverged")]
                if bad:
                    ax.plot([b[0] for b in bad], [b[1] for b in bad], "x", color="red", ms=8)
        ax.axhline(ceiling, color="red", lw=0.5, alpha=0.4)
        ax.text(0.02, ceiling * 0.55, "diverged (x)", color="red", fontsize=8, transform=ax.get_yaxis_transform())
        ax.set_xscale("symlog", linthresh=1.0)
        ticks = sorted({p["delay_ms"] for p in pts if float(p["delay_ms"]).is_integer()})  # the grid, not the bisection
        ax.set_xticks(ticks)
        ax.set_xticklabels(["%g" % t for t in ticks], fontsize=7)
        ax.set_xlim(-0.2, max(ticks) * 1.3 if max(ticks) > 0 else 1.0)
        ax.set_yscale("log")
        ax.set_xlabel("one-way delay on the sim's link [ms] (symlog)")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    axs[0].axhline(tol_mm, color="k", ls=":", label="%g mm" % tol_mm)
    axs[0].legend(fontsize=7, loc="center left")
    tol = doc.get("tolerated_delay_ms", {})
    summary = "; ".join("%s: %s" % (spec, ", ".join("%s %%: %s ms" % (l, "-" if v is None else "%g" % v)
                                                      for l, v in sorted(by.items(), key=lambda kv: float(kv[0]))))
                        for spec, by in sorted(tol.items()))
    fig.suptitle("prescribed-time catch in real time under network delay and loss (t_b = %g s)\n"
                 "delay tolerated for e(t_b) <= %g mm, by loss: %s" % (doc.get("t_b_s", 0), tol_mm, summary), fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.92))
    fig.savefig(d + "/network.png", dpi=100)


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] not in ("latency", "scale", "network"):
        sys.exit(__doc__)
    {"latency": latency, "scale": scale, "network": network}[sys.argv[1]](sys.argv[2])
