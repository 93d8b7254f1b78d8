#!/usr/bin/python3
"""Side-by-side figures of the two controllers (docs/controllers.md).

Flies variants of a scenario in process with `kairos run --inprocess
--controller smc_tbg|lee` and prints one markdown table row per case: e(t_b)
and the RMS error after the last TBG window per vehicle, the largest thrust,
and whether a vehicle diverged. A variant changes only the PLANT (airframe
mass and inertia, disturbance start) or Lee's integral gain; Lee's belief of
the airframe stays the scenario's controller.lee section.

  /usr/bin/python3 bench/compare_controllers.py [--kairos build/bin/kairos]
      [--scenario scenarios/catch.yaml] [--out /tmp/kairos-compare] [--plot docs/img/controllers-catch.png]
"""
import argparse
import copy
import json
import os
import subprocess
import sys

import yaml


def cases(base):
    """(name, scenario dict, extra note) for every compared case."""
    out = [("nominal plant", copy.deepcopy(base))]
    for mass_scale, inertia_scale in [(0.7, 1.0), (1.3, 1.0), (0.7, 1.3), (1.3, 0.7)]:
        s = copy.deepcopy(base)
        s["airframe"]["mass_kg"] = base["airframe"]["mass_kg"] * mass_scale
        s["airframe"]["inertia_kgm2"] = [[v * inertia_scale for v in row] for row in base["airframe"]["inertia_kgm2"]]
        out.append((f"plant mass x{mass_scale}, inertia x{inertia_scale}", s))
    s = copy.deepcopy(base)
    s["disturbance"]["start_s"] = 0.0
    s["disturbance"]["force_w_n"] = [0.3, -0.4, 0.0]  # 0.5 N
    out.append(("0.5 N wind from t = 0", s))
    return out


def run(kairos, scenario, controller, out_dir, extra_lee=None):
    os.makedirs(out_dir, exist_ok=True)
    s = copy.deepcopy(scenario)
    if extra_lee:
        s["controller"].setdefault("lee", {}).update(extra_lee)
    path = os.path.join(out_dir, "scenario.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(s, f)
    p = subprocess.run([kairos, "run", path, "--inprocess", "--controller", controller, "--no-plot", "--out", out_dir],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
    with open(os.path.join(out_dir, "metrics.json")) as f:
        m = json.load(f)
    return p.returncode, m


def mm(x):
    return "-" if x is None else f"{1000.0 * x:.3f}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--kairos", default="build/bin/kairos")
    ap.add_argument("--scenario", default="scenarios/catch.yaml")
    ap.add_argument("--out", default="/tmp/kairos-compare")
    ap.add_argument("--plot", default="", help="write a PNG of the nominal case's error over time for both controllers")
    a = ap.parse_args()
    with open(a.scenario) as f:
        base = yaml.safe_load(f)
    rows = []
    runs = [("smc_tbg", "smc_tbg", None), ("lee", "lee + I", None), ("lee", "lee, no I", {"ki": 0.0})]
    print("| case | controller | exit | e(t_b) per vehicle [mm] | RMS after t_b per vehicle [mm] | max thrust [N] | diverged |")
    print("|---|---|---|---|---|---|---|")
    for name, sc in cases(base):
        for ctl, label, extra in runs:
            d = os.path.join(a.out, name.replace(" ", "_").replace(",", "").replace("=", ""), label.replace(" ", "_").replace(",", ""))
            rc, m = run(a.kairos, sc, ctl, d, extra)
            v = m["vehicles"]
            print(f"| {name} | {label} | {rc} | {' / '.join(mm(x['arrival_error_m']) for x in v)} | "
                  f"{' / '.join(mm(x['rms_error_after_tb_m']) for x in v)} | {max(x['thrust_max_n'] for x in v):.2f} | "
                  f"{'yes' if any(x['diverged'] for x in v) else 'no'} |", flush=True)
            rows.append((name, label, d))
    if a.plot:
        plot(a.plot, [(label, d) for name, label, d in rows if name == "nominal plant"])
    return 0


def plot(png, runs):
    import csv

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4))
    for label, d in runs:
        t, e = [], []
        with open(os.path.join(d, "trajectory.csv")) as f:
            for row in csv.DictReader(f):
                if row["id"] != "0":
                    continue
                t.append(float(row["t_s"]))
                e.append(1000.0 * float(row["err_m"]))
        ax.semilogy(t, e, label=label, lw=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("|position error|, vehicle 0 [mm]")
    ax.set_title("catch.yaml: SMC + TBG and Lee SE(3)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(png, dpi=120)


if __name__ == "__main__":
    sys.exit(main())
