#!/usr/bin/python3
"""Figures of a `usv-sim paper` or `usv-sim run` output folder, read from its CSV files.

usage: plot_results.py DIR

DIR holds either metrics.json as a list of runs and case<N>_<method>/timeseries.csv (paper), or
metrics.json as one run and timeseries.csv (run, lockstep), or link_sweep.json (link-sweep:
link_sweep.png). Every vessel of the fleet is drawn
(leader, follower1 .. followerN, from the CSV's columns). Writes, per case (a run: prefix
"run_"): <prefix>trajectories.png, errors.png, attitude.png, velocities.png, inputs.png,
disturbances.png.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Vessel names in fleet order: the leader, then follower1 .. follower8.
FLEET = ["leader"] + [f"follower{j}" for j in range(1, 9)]
COLOURS = {v: f"C{k}" for k, v in enumerate(FLEET)}


def vessels_of(d):
    """The vessels whose columns a timeseries has, in fleet order."""
    return [v for v in FLEET if v + "_x_m" in d]
STYLES = {"nmpc": "-", "pid": "--"}
LABELS = {"nmpc": "Method 1 (QIH-MPC)", "pid": "Method 2 (PID)"}


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    cols = {name: [float(r[k]) for r in body] for k, name in enumerate(header)}
    return cols


def heading(case):
    return f"Case {case}" if isinstance(case, int) and case > 0 else "Run"


def style(method):
    return STYLES.get(method, ":")


def label(method):
    return LABELS.get(method, method)


def closest_approach(d):
    """(distance, k, a, b): the closest two vessels came at one sample, as metrics.json's min_separation_m."""
    best = None
    vessels = vessels_of(d)
    for k in range(len(d["t_s"])):
        for i, a in enumerate(vessels):
            for b in vessels[i + 1:]:
                dist = math.hypot(d[a + "_x_m"][k] - d[b + "_x_m"][k], d[a + "_y_m"][k] - d[b + "_y_m"][k])
                if best is None or dist < best[0]:
                    best = (dist, k, a, b)
    return best


def plot_trajectories(case, runs, out):
    fig, axes = plt.subplots(1, len(runs), figsize=(6.5 * len(runs), 6), squeeze=False)
    for ax, (method, d) in zip(axes[0], runs):
        closest = closest_approach(d)
        if closest is not None:
            dist, k, a, b = closest
            ax.plot([d[a + "_y_m"][k], d[b + "_y_m"][k]], [d[a + "_x_m"][k], d[b + "_x_m"][k]], "k-", lw=2.0,
                    label=f"closest: {a}-{b} {dist:.2f} m at {d['t_s'][k]:.1f} s")
        for v in vessels_of(d):
            ax.plot(d[v + "_y_m"], d[v + "_x_m"], color=COLOURS[v], lw=1.4, label=v)
            ax.plot(d[v + "_ref_y_m"], d[v + "_ref_x_m"], color=COLOURS[v], lw=0.9, ls=":",
                    label=v + " desired")
            ax.plot(d[v + "_y_m"][0], d[v + "_x_m"][0], "o", color=COLOURS[v], ms=4)
        ax.set_xlabel("y, east (m)")
        ax.set_ylabel("x, north (m)")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
        ax.set_title(f"{heading(case)}: {label(method)}")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def plot_per_vessel(case, runs, out, channels, ylabels, title, log_scale=False, band=None):
    vessels = vessels_of(runs[0][1])
    fig, axes = plt.subplots(len(channels), len(vessels), figsize=(5.3 * len(vessels), 3.0 * len(channels)),
                             squeeze=False, sharex=True)
    for row, (chan, ylab) in enumerate(zip(channels, ylabels)):
        for col, v in enumerate(vessels):
            ax = axes[row][col]
            for method, d in runs:
                for suffix, extra in chan:
                    key = v + "_" + suffix
                    if key not in d:
                        continue
                    y = d[key]
                    if log_scale:
                        y = [max(e, 1e-4) for e in y]
                    ax.plot(d["t_s"], y, ls=":" if extra.strip() in ("desired", "estimate") else style(method), lw=1.1,
                            label=f"{label(method)}{extra}")
            if log_scale:
                ax.set_yscale("log")
            if band is not None:
                ax.axhline(band, color="k", lw=0.6)
            ax.grid(alpha=0.3)
            if row == 0:
                ax.set_title(v)
            if col == 0:
                ax.set_ylabel(ylab)
            if row == len(channels) - 1:
                ax.set_xlabel("t (s)")
            if row == 0 and col == 0:
                ax.legend(fontsize=7)
    fig.suptitle(f"{heading(case)}: {title}")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def plot_link_sweep(out_dir):
    """link_sweep.png of a `usv-sim link-sweep` folder: worst follower MSSE against delay, one
    line per loss (solid independent, dashed bursts), unconverged points marked with a cross."""
    with open(os.path.join(out_dir, "link_sweep.json")) as f:
        sweep = json.load(f)
    fig, ax = plt.subplots(figsize=(8, 5))
    losses = sorted({p["loss"] for p in sweep["points"]})
    for k, loss in enumerate(losses):
        for burst in (False, True):
            pts = sorted((p for p in sweep["points"] if p["loss"] == loss and p["burst"] == burst),
                         key=lambda p: p["delay_s"])
            if not pts:
                continue
            xs = [p["delay_s"] for p in pts]
            ys = [max(p["followers_msse_m"]) for p in pts]
            label = f"loss {100 * loss:.0f} %" + (" (bursts)" if burst else "")
            ax.plot(xs, ys, "--" if burst else "-", marker="o", color=f"C{k}", label=label)
            bad = [(x, y) for x, y, p in zip(xs, ys, pts) if not p["converged"]]
            if bad:
                ax.plot([b[0] for b in bad], [b[1] for b in bad], "x", color="k", markersize=10)
    ax.set_xlabel("one-way delay (s)")
    ax.set_ylabel("worst follower MSSE (m)")
    ax.set_yscale("log")
    ax.set_title(f"case {sweep['case']}: the formation against the link's quality (x: a follower did not converge)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "link_sweep.png"), dpi=100)
    plt.close(fig)
    print(f"plot_results.py: link sweep of case {sweep['case']}: link_sweep.png in {out_dir}")
    return 0


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip(), file=sys.stderr if len(argv) != 2 else sys.stdout)
        return 0 if len(argv) == 2 else 2
    out_dir = argv[1]
    if os.path.exists(os.path.join(out_dir, "link_sweep.json")):
        return plot_link_sweep(out_dir)
    with open(os.path.join(out_dir, "metrics.json")) as f:
        metrics = json.load(f)
    groups = []  # (title, prefix, band, [(method, timeseries)])
    if isinstance(metrics, dict):  # one run: usv-sim run or lockstep
        runs = [(metrics["method"], read_csv(os.path.join(out_dir, "timeseries.csv")))]
        groups.append((metrics.get("case", 0), os.path.join(out_dir, "run_"), metrics.get("band_m", 0.5), runs))
    else:
        cases = {}
        for run in metrics:
            cases.setdefault(run["case"], []).append(run)
        for case, case_runs in sorted(cases.items()):
            runs = []
            for run in case_runs:
                path = os.path.join(out_dir, f"case{case}_{run['method']}", "timeseries.csv")
                runs.append((run["method"], read_csv(path)))
            groups.append((case, os.path.join(out_dir, f"case{case}_"), case_runs[0].get("band_m", 0.5), runs))
    for case, prefix, band, runs in groups:
        plot_trajectories(case, runs, prefix + "trajectories.png")
        plot_per_vessel(case, runs, prefix + "errors.png", [[("error_m", "")]], ["position error (m)"],
                        "position errors (band shown)", log_scale=True, band=band)
        plot_per_vessel(case, runs, prefix + "attitude.png",
                        [[("phi_rad", "")], [("psi_rad", ""), ("psid_rad", " desired")]],
                        ["roll (rad)", "heading (rad)"], "roll and heading")
        plot_per_vessel(case, runs, prefix + "velocities.png",
                        [[("u_mps", ""), ("ud_mps", " desired")], [("v_mps", ""), ("vd_mps", " desired")],
                         [("p_radps", "")], [("r_radps", ""), ("rd_radps", " desired")]],
                        ["surge u (m/s)", "sway v (m/s)", "roll rate p (rad/s)", "yaw rate r (rad/s)"], "velocities")
        plot_per_vessel(case, runs, prefix + "inputs.png",
                        [[("tau_u_n", "")], [("tau_p_nm", "")], [("tau_r_nm", "")]],
                        ["tau_u (N)", "tau_p (N m)", "tau_r (N m)"], "control inputs")
        plot_per_vessel(case, runs, prefix + "disturbances.png",
                        [[("d_u_n", " true"), ("dhat_u_n", " estimate")], [("d_v_n", " true"), ("dhat_v_n", " estimate")],
                         [("d_p_nm", " true"), ("dhat_p_nm", " estimate")], [("d_r_nm", " true"), ("dhat_r_nm", " estimate")]],
                        ["d_u (N)", "d_v (N)", "d_p (N m)", "d_r (N m)"], "disturbances and their estimates")
        print(f"plot_results.py: {heading(case).lower()}: 6 figures in {out_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
