#!/usr/bin/env python3
"""A lower bound on each follower's RMSE under the leader's recorded motion (docs/mpc.md, "The
followers against the article"): a point mass from rest at the follower's initial position,
pushed by at most Table 2's surge force (50 N, ramped by 10 N per control period) against the
hull's surge drag, in any direction, with no turning and no sway, is at most R(t) from where it
started; the error against the metric's slot S(t) (the leader's recorded pose, Eq. 2) is then at
least |S(t) - p0| - R(t). Prints, per follower, the run's RMSE and the bound, and the first
instant at which that lower bound falls inside the band: no follower under those limits can have
converged (entered the band for good) earlier, beside the run's own convergence instant.

usage: follower_rmse_bound.py RUN_DIR SCENARIO_FILE
  RUN_DIR        a folder written by `usv-sim run` (timeseries.csv, metrics.json)
  SCENARIO_FILE  the scenario it ran, for the offsets (e.g. sim_host/scenarios/case1.scn)
"""
import csv
import json
import math
import os
import sys

# Table 1 and Table 2 (paper.md): surge inertia m - X_udot, drag X_u + X_uu |u|, the bounds.
M11_KG = 30.48 + 0.93
X_U_KGPS = 13.5
X_UU_KGPM = 3.9
TAU_U_MAX_N = 50.0
DTAU_U_MAX_N = 10.0


def reach_m(times_s, period_s, dt_s=0.001):
    """Distance covered from rest at each of the (sorted) times under full surge force, ramped at
    the increment bound, against the drag."""
    out = []
    u = x = t = 0.0
    for t_s in times_s:
        while t < t_s - 1e-12:
            tau = min(TAU_U_MAX_N, DTAU_U_MAX_N * (math.floor(t / period_s + 1e-9) + 1))
            u += dt_s * (tau - (X_U_KGPS + X_UU_KGPM * abs(u)) * u) / M11_KG
            x += dt_s * u
            t += dt_s
        out.append(x)
    return out


def offsets(path):
    out = {}
    with open(path) as f:
        for line in f:
            key, _, value = line.split("#")[0].partition("=")
            key = key.strip()
            if key.startswith("offset") and key.endswith("_m") and key[6:-2].isdigit():
                lx, ly = (float(v) for v in value.split(","))
                out[int(key[6:-2])] = (lx, ly)
    return out


def main(argv):
    if len(argv) == 2 and argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0
    if len(argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    run_dir, scenario = argv[1], argv[2]
    try:
        with open(os.path.join(run_dir, "metrics.json")) as f:
            metrics = json.load(f)
        period_s = float(metrics["period_s"])
        band_m = float(metrics["band_m"])
        convergence_s = {v["name"]: v.get("convergence_s") for v in metrics["vessels"]}
        with open(os.path.join(run_dir, "timeseries.csv")) as f:
            rows = list(csv.DictReader(f))
        slots = offsets(scenario)
    except (OSError, KeyError, ValueError) as e:
        print(f"follower_rmse_bound.py: {e}", file=sys.stderr)
        return 2
    if not rows or not slots:
        print("follower_rmse_bound.py: no samples or no offsets", file=sys.stderr)
        return 2
    times = [float(r["t_s"]) for r in rows]
    reach = reach_m(times, period_s)
    for j, (lx, ly) in sorted(slots.items()):
        name = f"follower{j}"
        if f"{name}_x_m" not in rows[0]:
            continue
        p0 = (float(rows[0][f"{name}_x_m"]), float(rows[0][f"{name}_y_m"]))
        bound2 = error2 = 0.0
        earliest_s = None
        for t_s, r, reached_m in zip(times, rows, reach):
            psi = float(r["leader_psi_rad"])
            sx = float(r["leader_x_m"]) + math.cos(psi) * lx - math.sin(psi) * ly
            sy = float(r["leader_y_m"]) + math.sin(psi) * lx + math.cos(psi) * ly
            gap_m = max(0.0, math.hypot(sx - p0[0], sy - p0[1]) - reached_m)
            if earliest_s is None and gap_m < band_m:
                earliest_s = t_s
            bound2 += gap_m ** 2
            error2 += float(r[f"{name}_error_m"]) ** 2
        n = len(rows)
        earliest = "never" if earliest_s is None else f"{earliest_s:.1f} s"
        converged = convergence_s.get(name)
        run = "not converged" if converged is None else f"{converged:.1f} s"
        print(f"{name}: RMSE {math.sqrt(error2 / n):.3f} m, point-mass bound {math.sqrt(bound2 / n):.3f} m; "
              f"convergence {run}, point-mass earliest {earliest}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
