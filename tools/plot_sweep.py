#!/usr/bin/python3
"""Render the e(t_b) distribution of one or more `kairos sweep` results.

Usage: /usr/bin/python3 tools/plot_sweep.py SWEEP.json [SWEEP.json ...] OUT.png
(needs python3-matplotlib, python3-numpy). Several sweep.json files (e.g. one
per controller) are drawn over each other. Left: histogram of e(t_b) on a log
axis; right: e(t_b) against the mass scale, diverged cases marked at the top.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(paths, out):
    sweeps = [json.load(open(p)) for p in paths]
    fig, (ax_h, ax_m) = plt.subplots(1, 2, figsize=(13, 5))
    values = [1e3 * c["e_tb_m"] for s in sweeps for c in s["cases"] if c["e_tb_m"] is not None and c["e_tb_m"] > 0]
    lo, hi = (min(values), max(values)) if values else (1e-3, 1.0)
    bins = np.logspace(np.log10(lo) - 0.05, np.log10(hi) + 0.05, 30)
    top = hi * 2.0
    for n, s in enumerate(sweeps):
        color = plt.cm.tab10(n % 10)
        ok = [c for c in s["cases"] if not c["diverged"] and c["e_tb_m"] is not None]
        bad = [c for c in s["cases"] if c["diverged"]]
        summ = s["summary"]
        label = "%s (%s): %d cases, %d diverged" % (s["controller"], s["scenario"], summ["cases"], summ["diverged"])
        e = np.array([1e3 * c["e_tb_m"] for c in ok])
        ax_h.hist(e[e > 0], bins=bins, histtype="step", linewidth=2, color=color, label=label)
        ax_m.scatter([c["mass_scale"] for c in ok], e, s=14, color=color, label=label)
        if bad:
            ax_m.scatter([c["mass_scale"] for c in bad], [top] * len(bad), marker="x", s=40, color=color,
                         label="%s: diverged (drawn at the top)" % s["controller"])
    ax_h.set_xscale("log")
    ax_h.set_xlabel("e(t_b) [mm]")
    ax_h.set_ylabel("cases")
    ax_h.set_title("arrival error at t_b, cases that did not diverge")
    ax_h.legend(fontsize=8)
    ax_m.set_yscale("log")
    ax_m.set_xlabel("mass scale")
    ax_m.set_ylabel("e(t_b) [mm]")
    ax_m.set_title("e(t_b) against the plant's mass")
    ax_m.grid(True, which="both", alpha=0.3)
    ax_m.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1:-1], sys.argv[-1])
