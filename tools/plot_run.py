#!/usr/bin/python3
"""Render plot.png of a kairos run directory, in the spirit of the paper's Fig. 2:
3-D paths with the meeting point, position error on a log axis, attitude
(thrust-axis) error and thrust against time.

Usage: /usr/bin/python3 tools/plot_run.py RUN_DIR   (needs python3-matplotlib, python3-numpy)
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

MAX_DRAWN = 16  # vehicles drawn; larger swarms are summarised by the first ones


def main(run_dir):
    csv = os.path.join(run_dir, "trajectory.csv")
    metrics_path = os.path.join(run_dir, "metrics.json")
    with open(csv) as f:
        header = f.readline().strip().split(",")
    col = {name: i for i, name in enumerate(header)}
    data = np.loadtxt(csv, delimiter=",", skiprows=1, ndmin=2)
    metrics = json.load(open(metrics_path)) if os.path.exists(metrics_path) else {}
    t_b = metrics.get("t_b_s")
    ids = np.unique(data[:, col["id"]]).astype(int)
    drawn = ids[:MAX_DRAWN]

    fig = plt.figure(figsize=(13, 9))
    ax3 = fig.add_subplot(2, 2, 1, projection="3d")
    ax_e = fig.add_subplot(2, 2, 2)
    ax_a = fig.add_subplot(2, 2, 3)
    ax_t = fig.add_subplot(2, 2, 4)
    colors = plt.cm.tab10(np.linspace(0, 1, 10))
    vehicles = {v["id"]: v for v in metrics.get("vehicles", [])}
    for n, vid in enumerate(drawn):
        rows = data[data[:, col["id"]] == vid]
        t = rows[:, col["t_s"]]
        c = colors[n % 10]
        ax3.plot(rows[:, col["p_x"]], rows[:, col["p_y"]], rows[:, col["p_z"]], color=c, lw=1.2, label=f"vehicle {vid}")
        ax3.scatter(rows[0, col["p_x"]], rows[0, col["p_y"]], rows[0, col["p_z"]], color=c, marker="o", s=20)
        if t_b is not None:
            k = np.argmin(np.abs(t - t_b))
            ax3.scatter(rows[k, col["ref_x"]], rows[k, col["ref_y"]], rows[k, col["ref_z"]], color=c, marker="x", s=60)
        err = np.maximum(rows[:, col["err_m"]], 1e-7)
        label = f"vehicle {vid}"
        if vid in vehicles and vehicles[vid].get("arrival_error_m") is not None:
            label += f": e(t_b) = {vehicles[vid]['arrival_error_m'] * 1e3:.2f} mm"
        ax_e.semilogy(t, err, color=c, lw=1.0, label=label)
        ax_a.semilogy(t, np.maximum(rows[:, col["att_err_deg"]], 1e-4), color=c, lw=1.0)
        ax_t.plot(t, rows[:, col["thrust_n"]], color=c, lw=1.0)
    # Equal scale on the three axes, so circles look like circles.
    sel = np.isin(data[:, col["id"]], drawn)
    pts = data[sel][:, [col["p_x"], col["p_y"], col["p_z"]]]
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    mid, span = (lo + hi) / 2, max(float((hi - lo).max()), 0.5) / 2
    ax3.set_xlim(mid[0] - span, mid[0] + span)
    ax3.set_ylim(mid[1] - span, mid[1] + span)
    ax3.set_zlim(mid[2] - span, mid[2] + span)
    ax3.set_xlabel("x east [m]")
    ax3.set_ylabel("y north [m]")
    ax3.set_zlabel("z up [m]")
    ax3.set_title("paths (o start, x contact point at t_b)")
    ax3.legend(loc="upper left", fontsize=7)
    for ax in (ax_e, ax_a, ax_t):
        if t_b is not None:
            ax.axvline(t_b, color="k", ls="--", lw=0.8)
        ax.set_xlabel("t [s]")
        ax.grid(True, which="both", alpha=0.3)
    ax_e.set_ylabel("|xi - xi_d| [m]")
    ax_e.set_title("position error (true state) — t_b dashed")
    ax_e.legend(fontsize=7)
    ax_a.set_ylabel("thrust-axis error [deg]")
    ax_a.set_title("attitude error: body z vs ideal thrust axis of the reference")
    ax_t.set_ylabel("T [N]")
    ax_t.set_title("commanded thrust")
    title = f"kairos {metrics.get('scenario', '')}: {len(ids)} vehicle(s), mode {metrics.get('mode', '?')}, dds {metrics.get('dds', '?')}"
    if "success" in metrics:
        title += " — " + ("success" if metrics["success"] else "FAILED: " + metrics.get("failure", ""))
    if len(ids) > MAX_DRAWN:
        title += f" (first {MAX_DRAWN} drawn)"
    fig.suptitle(title)
    fig.tight_layout()
    out = os.path.join(run_dir, "plot.png")
    fig.savefig(out + ".tmp.png", dpi=110)
    os.replace(out + ".tmp.png", out)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print("usage: plot_run.py RUN_DIR", file=sys.stderr)
        sys.exit(3)
    main(sys.argv[1])
