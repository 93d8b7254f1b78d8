#!/usr/bin/python3
"""Render drift.png of a kairos run with a moving target (e.g. scenarios/catch-drift.yaml):
top view (x-y) and x against time of the balloon's true path, the planner's
estimate, each vehicle's path and its contact point in every plan revision.

Usage: /usr/bin/python3 tools/plot_drift.py RUN_DIR [OUT.png]
Reads RUN_DIR/target.csv, revisions.csv and trajectory.csv (kairos run --inprocess).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def table(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]} if rows else {}


def main(run_dir, out):
    tg = table(os.path.join(run_dir, "target.csv"))
    rv = table(os.path.join(run_dir, "revisions.csv"))
    tr = table(os.path.join(run_dir, "trajectory.csv"))
    fig, (top, xt) = plt.subplots(1, 2, figsize=(13, 6))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]

    top.plot(tg["true_x"], tg["true_y"], "k-", lw=2, label="balloon (true)")
    top.plot(tg["est_x"], tg["est_y"], "--", color="tab:gray", lw=1, label="estimate")
    top.plot(rv["target_x"], rv["target_y"], "kx", ms=5, label="predicted at $t_b$ (per revision)")
    xt.plot(tg["t_s"], tg["true_x"], "k-", lw=2, label="balloon x (true)")
    xt.plot(tg["t_s"], tg["fix_x"], ".", color="tab:gray", ms=1.5, label="fixes")
    xt.plot(tg["t_s"], tg["est_x"], "--", color="tab:gray", lw=1, label="estimate")
    vehicles = sorted(set(rv["vehicle"].astype(int)))
    for v in vehicles:
        c = colors[v % len(colors)]
        sel = rv["vehicle"].astype(int) == v
        n = int(sel.sum())
        alpha = np.linspace(0.25, 1.0, n)
        top.scatter(rv["contact_x"][sel], rv["contact_y"][sel], s=18, color=c, alpha=alpha,
                    label=f"vehicle {v}: contact point, {n} revisions")
        xt.plot(rv["t_s"][sel], rv["contact_x"][sel], "o", color=c, ms=3)
        if tr:
            s = tr["id"].astype(int) == v
            top.plot(tr["p_x"][s], tr["p_y"][s], "-", color=c, lw=0.8, alpha=0.7)
            xt.plot(tr["t_s"][s], tr["p_x"][s], "-", color=c, lw=0.8, alpha=0.7, label=f"vehicle {v} x")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.set_aspect("equal", adjustable="datalim")
    top.set_title("top view: balloon, estimate, contact point per revision")
    top.legend(fontsize=8, loc="best")
    xt.set_xlabel("t [s]")
    xt.set_ylabel("x [m]")
    xt.set_title("x against time (contact points at the revision's time)")
    xt.legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: plot_drift.py RUN_DIR [OUT.png]")
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else os.path.join(sys.argv[1], "drift.png"))
